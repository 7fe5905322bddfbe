"""Face fit inside Blender: the model's template put onto an artist's mesh, kept with the mesh,
and one shape key per expression written through it."""
import threading

import numpy as np

from ..blender import face_parts, mesh_arrays, shape_keys
from ..blender.landmarks import landmarks_from_empties
from ..core.errors import HyojoError
from ..core.fit import face_fit
from ..core.naming import blink_key_name, key_names

# The fit is saved on the mesh under this custom property (old .blend files carry this name), so
# keys and sliders work after reopening; _fits caches what was read back, keyed by mesh.
BINDING_PROPERTY = "hyojo_binding"
_fits = {}


def _mesh_key(obj):
    return obj.data.session_uid if hasattr(obj.data, "session_uid") else obj.data.name


def fit_face(obj, model, landmarks=None, progress=None):
    """Fit the model's template to `obj`'s mesh and keep the fit on the mesh: direct for the
    template topology, else from landmarks (a dict name -> xyz in the object's coordinates, or the
    empties parented to it). Returns the fit."""
    if obj is None or obj.type != "MESH":
        raise HyojoError("choose a mesh object as the target face")
    mesh = obj.data
    vertices = mesh_arrays.vertex_positions(mesh) if mesh.shape_keys is None else shape_keys.basis_positions(obj)
    if landmarks is None:
        landmarks = landmarks_from_empties(obj) or None
    offsets, indices = mesh_arrays.polygons(mesh) if landmarks else (None, None)
    fit = face_fit.bind_face(model, vertices, offsets, indices, landmarks, progress=progress)
    _store_fit(obj, fit)
    return fit


# The name this function had before "registration" came to mean scans only; kept for scripts.
register_face = fit_face


def _store_fit(obj, fit):
    data = {"kind": fit.kind, "frame": fit.frame.ravel().tolist(), "vertices": len(obj.data.vertices)}
    if fit.kind == "surface":
        data.update(bind_vertices=fit.vertices.ravel().tolist(), bind_weights=fit.weights.ravel().tolist(),
                    falloff=fit.falloff.tolist())
    obj.data[BINDING_PROPERTY] = data
    _fits[_mesh_key(obj)] = fit


def binding_of(obj):
    """The object's face fit (from the cache, or read back from the .blend's properties); None
    when it has none or the mesh's vertex count changed since."""
    uid = _mesh_key(obj)
    cached = _fits.get(uid)
    if cached is not None and (cached.kind == "template" or len(cached.falloff) == len(obj.data.vertices)):
        return cached
    data = obj.data.get(BINDING_PROPERTY)
    if data is None or data.get("vertices") != len(obj.data.vertices):
        return None
    frame = np.array(data["frame"], np.float32).reshape(3, 3)
    if data["kind"] == "template":
        fit = face_fit.FaceBinding("template", frame)
    else:
        fit = face_fit.FaceBinding("surface", frame,
                                   np.array(data["bind_vertices"], np.int32).reshape(-1, 3),
                                   np.array(data["bind_weights"], np.float32).reshape(-1, 3),
                                   np.array(data["falloff"], np.float32))
    _fits[uid] = fit
    return fit


def add_expression_shape_keys(obj, model, strength=1.0, naming="hyojo", strengths=None, landmarks=None,
                              progress=None):
    """One shape key per expression on `obj` (its Basis is the neutral). Replaces only keys Hyojo
    made; returns the key names. `strengths` (expression -> q) overrides `strength` per expression."""
    names = key_names(naming)
    # The blink needs the face pack: read it on another thread while the fit's factorisations keep
    # one core busy, so a session's first keys do not wait for it afterwards.
    reading = threading.Thread(target=_read_face_pack_quietly, daemon=True)
    reading.start()
    try:
        fit = fit_face(obj, model, landmarks, progress=progress)
    finally:
        reading.join()
    strengths = strengths or {}
    displacements = {names[e]: fit.displacement(model, e, strengths.get(e, strength)) for e in model.expressions}
    blink = _blink(model)
    if blink is not None:   # the speech keys blink with it (core.speech.blinks)
        displacements[blink_key_name(naming)] = fit.carry(blink)
    try:
        names = shape_keys.write_keys(obj, displacements)
    except ValueError as error:
        raise HyojoError(str(error)) from None
    if face_parts.parts_of(obj) is not None:
        face_parts.add_face_parts(obj)  # its keys follow the new ones (names, strengths)
    return names


def _read_face_pack_quietly():
    """Loads (and caches) the face pack; a bad pack is left for _blink to report."""
    from ..core.face_pack import load_face_pack
    try:
        load_face_pack()
    except Exception:  # noqa: BLE001 -- reported by the call in _blink, on the calling thread
        pass


def _blink(model):
    """The face pack's blink on the model's template (None when the template is not the pack's)."""
    from ..core.blink_shape import blink_displacement
    from ..core.face_pack import load_face_pack
    return blink_displacement(load_face_pack(), model.template_vertices)


def update_expression_key(obj, model, expression, strength, naming="hyojo"):
    """Rewrites one expression's key for a new strength (the live slider)."""
    fit = binding_of(obj)
    name = key_names(naming)[expression]
    if fit is None or name not in shape_keys.hyojo_key_names(obj):
        return False
    shape_keys.set_key_offset(obj, name, fit.displacement(model, expression, strength))
    face_parts.refresh_part_keys(obj, [name])
    return True
