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
    vertices = shape_keys.read_basis(obj)  # read afresh, so a fit always sees the Basis as it is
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
    # The blink needs the face pack: read it on another thread while the fit's factorisations keep
    # one core busy, so a session's first keys do not wait for it afterwards.
    reading = threading.Thread(target=_read_face_pack_quietly, daemon=True)
    reading.start()
    try:
        fit_face(obj, model, landmarks, progress=progress)
    finally:
        reading.join()
    return write_expression_keys(obj, model, strength, naming, strengths)


def write_expression_keys(obj, model, strength=1.0, naming="hyojo", strengths=None):
    """The expression keys (and the blink) written through the face's fit (fit_face first)."""
    fit = binding_of(obj)
    if fit is None:
        raise HyojoError("%s has no face fit for this mesh; add the expression keys again" % obj.name)
    names = key_names(naming)
    strengths = strengths or {}
    basis = shape_keys.basis_positions(obj, writable=False)
    positions = {names[e]: _key_positions(model, fit, e, strengths.get(e, strength), basis)
                 for e in model.expressions}
    blink = _blink(model)
    if blink is not None:   # the speech keys blink with it (core.speech.blinks)
        positions[blink_key_name(naming)] = basis + fit.carry(blink)
    try:
        names = shape_keys.write_key_positions(obj, positions)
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


# Up to this many PCA modes, a face keeps the model's rows carried onto it and a key is one
# streaming pass over K+2 arrays of the face's size; beyond, carrying D on every move reads less
# (the K template rows, then the binding's gather). Both give the key to float rounding; a face
# takes one or the other for every key, so a slider move and a fresh write agree to the bit.
FACE_SPACE_MODES = 6
_carried_rows = {}


def _key_positions(model, fit, expression, strength, basis, out=None, scratch=None):
    """basis + the expression's displacement carried onto the face, in one native pass (into `out`
    and with `scratch` when given, see Model.key_positions)."""
    binding = None if fit.kind == "template" else (fit.vertices, fit.weights, fit.falloff)
    out = np.empty(basis.shape, np.float32) if out is None else out
    if model.components <= FACE_SPACE_MODES:
        rows = _rows_carried_onto(model, fit, binding, len(basis))
        return model.key_positions_from_rows(expression, strength, rows, basis, out)
    return model.key_positions(expression, strength, basis, fit.frame, out, binding, scratch)


def _rows_carried_onto(model, fit, binding, face_vertices):
    """The model's rows carried onto the face, kept while the model and the fit are the same objects
    (a new fit or a reloaded model is a new object)."""
    kept = _carried_rows.get((id(model), id(fit)))
    if kept is None or kept[0] is not model or kept[1] is not fit or kept[2].shape[1] != 3 * face_vertices:
        if len(_carried_rows) >= 16:   # a few faces and models in a scene; beyond, start afresh
            _carried_rows.clear()
        kept = _carried_rows[(id(model), id(fit))] = (model, fit, model.carried_rows(fit.frame, face_vertices, binding))
    return kept[2]


# The face pack's blink on a model's template, by model (computing it takes a similarity fit of the
# whole skin); models are few and cached by api.model, so this stays small.
_blinks = {}


def _blink(model):
    """The face pack's blink on the model's template (None when the template is not the pack's)."""
    cached = _blinks.get(id(model))
    if cached is None or cached[0] is not model:
        from ..core.blink_shape import blink_displacement
        from ..core.face_pack import load_face_pack
        cached = _blinks[id(model)] = (model, blink_displacement(load_face_pack(), model.template_vertices))
    return cached[1]


# The slider's output and working arrays, by mesh, reused from one move to the next: a drag is
# hundreds of moves, and fresh arrays of the face's size cost a tenth of the arithmetic.
_slider_buffers = {}


def _slider_arrays(obj, model, basis):
    """(out like basis, scratch of 3 x the template's vertices), kept for the next move."""
    uid = _mesh_key(obj)
    kept = _slider_buffers.get(uid)
    if kept is None or kept[0].shape != basis.shape or kept[1].size != 3 * model.vertex_count:
        if len(_slider_buffers) >= 16:   # a few faces in a scene; beyond, start afresh
            _slider_buffers.clear()
        kept = _slider_buffers[uid] = (np.empty(basis.shape, np.float32), np.empty(3 * model.vertex_count, np.float32))
    return kept


def update_expression_key(obj, model, expression, strength, naming="hyojo"):
    """Rewrites one expression's key for a new strength (the live slider): the Basis read in place
    (shape_keys.basis_positions), one native pass into arrays kept between moves, one foreach_set."""
    fit = binding_of(obj)
    name = key_names(naming)[expression]
    if fit is None or not shape_keys.is_hyojo_key(obj, name):
        return False
    basis = shape_keys.basis_positions(obj, writable=False)
    positions = _key_positions(model, fit, expression, strength, basis, *_slider_arrays(obj, model, basis))
    shape_keys.set_key_positions(obj, name, positions)
    face_parts.refresh_part_keys(obj, [name])
    return True
