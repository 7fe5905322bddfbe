"""Hyojo's Python API inside Blender. The operators call these same functions.

    import hyojo.api as hy
    model = hy.load_model("/path/face.hyojo")
    names = hy.add_expression_shape_keys(bpy.context.object, model, strength=1.0, naming="vrm")
"""
import os

import numpy as np

from .blender import mesh_arrays, shape_keys
from .core import face_fit
from .core.errors import HyojoError
from .core.model import Model, build_model_from_folder
from .core.naming import key_names

# Loaded models and face bindings are caches of files and of registration work (keyed by path and
# by object); the state itself lives in the .blend (paths, strengths, bindings as properties).
_models = {}
_bindings = {}
BINDING_PROPERTY = "hyojo_binding"


def load_model(path):
    """Load a .hyojo model (cached by path and modification time)."""
    path = os.path.abspath(bpy_path(path))
    stamp = os.path.getmtime(path) if os.path.exists(path) else None
    cached = _models.get(path)
    if cached is None or cached[0] != stamp:
        _models[path] = (stamp, Model.load(path))
    return _models[path][1]


def bpy_path(path):
    import bpy
    return bpy.path.abspath(path) if path.startswith("//") else path


def build_model(db_dir, progress=None, **options):
    """Build a model from a database folder (see hyojo.core.model.build_model for the options)."""
    model, _db = build_model_from_folder(bpy_path(db_dir), progress=progress, **options)
    return model


def landmarks_from_empties(obj):
    """Landmarks placed as empties parented to `obj`, in obj's coordinates. An empty's landmark is
    its 'hyojo_landmark' property, else its name 'hyojo_lm:NAME' (Blender may add '.001')."""
    points = {}
    inverse = obj.matrix_world.inverted()
    for child in obj.children:
        name = landmark_name(child)
        if name:
            points[name] = list(inverse @ child.matrix_world.translation)
    return points


def landmark_name(empty):
    if empty.type != "EMPTY":
        return None
    if "hyojo_landmark" in empty:
        return str(empty["hyojo_landmark"])
    if empty.name.startswith("hyojo_lm:"):
        return empty.name.split(":", 1)[1].split(".")[0]
    return None


def register_face(obj, model, landmarks=None, progress=None):
    """Bind `obj`'s mesh to the model: direct for the template topology, else registration from
    landmarks (a dict name -> xyz in the object's coordinates, or the empties parented to it)."""
    if obj is None or obj.type != "MESH":
        raise HyojoError("choose a mesh object as the target face")
    mesh = obj.data
    vertices = mesh_arrays.vertex_positions(mesh) if mesh.shape_keys is None else shape_keys.basis_positions(obj)
    if landmarks is None:
        landmarks = landmarks_from_empties(obj) or None
    offsets, indices = mesh_arrays.polygons(mesh) if landmarks else (None, None)
    binding = face_fit.bind_face(model, vertices, offsets, indices, landmarks, progress=progress)
    _store_binding(obj, binding)
    return binding


def _store_binding(obj, binding):
    data = {"kind": binding.kind, "frame": binding.frame.ravel().tolist(), "vertices": len(obj.data.vertices)}
    if binding.kind == "surface":
        data.update(bind_vertices=binding.vertices.ravel().tolist(), bind_weights=binding.weights.ravel().tolist(),
                    falloff=binding.falloff.tolist())
    obj.data[BINDING_PROPERTY] = data
    _bindings[obj.data.session_uid if hasattr(obj.data, "session_uid") else obj.data.name] = binding


def binding_of(obj):
    """The object's stored binding (from the cache, or rebuilt from the .blend's properties)."""
    uid = obj.data.session_uid if hasattr(obj.data, "session_uid") else obj.data.name
    cached = _bindings.get(uid)
    if cached is not None and (cached.kind == "template" or len(cached.falloff) == len(obj.data.vertices)):
        return cached
    data = obj.data.get(BINDING_PROPERTY)
    if data is None or data.get("vertices") != len(obj.data.vertices):
        return None
    frame = np.array(data["frame"], np.float32).reshape(3, 3)
    if data["kind"] == "template":
        binding = face_fit.FaceBinding("template", frame)
    else:
        binding = face_fit.FaceBinding("surface", frame,
                                       np.array(data["bind_vertices"], np.int32).reshape(-1, 3),
                                       np.array(data["bind_weights"], np.float32).reshape(-1, 3),
                                       np.array(data["falloff"], np.float32))
    _bindings[uid] = binding
    return binding


def add_expression_shape_keys(obj, model, strength=1.0, naming="hyojo", strengths=None, landmarks=None,
                              progress=None):
    """One shape key per expression on `obj` (its Basis is the neutral). Replaces only keys Hyojo
    made; returns the key names. `strengths` (expression -> q) overrides `strength` per expression."""
    names = key_names(naming)
    binding = register_face(obj, model, landmarks, progress=progress)
    strengths = strengths or {}
    displacements = {names[e]: binding.displacement(model, e, strengths.get(e, strength)) for e in model.expressions}
    try:
        return shape_keys.write_keys(obj, displacements)
    except ValueError as error:
        raise HyojoError(str(error)) from None


def update_expression_key(obj, model, expression, strength, naming="hyojo"):
    """Rewrites one expression's key for a new strength (the live slider)."""
    binding = binding_of(obj)
    name = key_names(naming)[expression]
    if binding is None or name not in shape_keys.hyojo_key_names(obj):
        return False
    shape_keys.set_key_offset(obj, name, binding.displacement(model, expression, strength))
    return True
