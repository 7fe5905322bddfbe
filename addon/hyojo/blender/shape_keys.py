"""Hyojo's shape keys on an object: written with foreach_set, tagged, and only ever replacing our own.

The names of the keys Hyojo made are kept on the object's Key datablock (custom property
``hyojo_keys``), so the artist's own keys are never touched.
"""
import numpy as np

from . import key_views, mesh_arrays

TAG = "hyojo_keys"


def hyojo_key_names(obj):
    key = obj.data.shape_keys
    if key is None or TAG not in key:
        return []
    return [n for n in key[TAG] if n in key.key_blocks]


def is_hyojo_key(obj, name):
    """Whether `name` is one of the keys Hyojo made on obj (hyojo_key_names without the list)."""
    key = obj.data.shape_keys
    return key is not None and TAG in key and name in key[TAG] and name in key.key_blocks


# The Basis key's coordinates are read through key_views' view of Blender's own array where it is
# packed (every Blender so far): always the key as it is now, so an edit in edit mode, sculpting,
# undo or a script writing the vertices or the Basis alone is seen by the next slider move, at no
# copy. Elsewhere they are kept per mesh while the mesh's own vertex positions stay the same:
# Blender reads a key's coordinates one point at a time (as slowly as foreach_set writes them), the
# vertex positions as one array, about 20x faster; a script that writes the Basis key's data alone
# then calls read_basis (as fitting a face does) so the next slider move sees it.
_basis_cache = {}
_BASIS_CACHE_MESHES = 16  # a few faces in a scene; beyond, start afresh


def _id_key(data_block):
    return data_block.session_uid if hasattr(data_block, "session_uid") else data_block.as_pointer()


def basis_positions(obj, writable=True):
    """The reference (neutral) shape the expressions are offsets from: a fresh (N, 3) array, or with
    writable=False a read-only one that may be Blender's own array (the slider's path: no copy),
    good until the object's keys next change."""
    key = obj.data.shape_keys
    if key is None:
        return mesh_arrays.vertex_positions(obj.data)
    view = key_views.key_view(key.reference_key)
    if view is not None:
        return view.copy() if writable else view
    vertices = mesh_arrays.vertex_positions(obj.data)
    cached = _basis_cache.get(_basis_id(obj))
    if cached is None or not np.array_equal(cached[0], vertices):
        read_basis(obj, vertices)
        cached = _basis_cache[_basis_id(obj)]
    return cached[1].copy() if writable else cached[1]


def _basis_id(obj):
    key = obj.data.shape_keys
    return _id_key(obj.data), _id_key(key), key.reference_key.name


def read_basis(obj, vertices=None):
    """The Basis key's coordinates read from Blender (not from the cache), which they then refresh."""
    key = obj.data.shape_keys
    if key is None:
        return mesh_arrays.vertex_positions(obj.data)
    co = np.empty(3 * len(key.reference_key.data), np.float32)
    key.reference_key.data.foreach_get("co", co)
    co = co.reshape(-1, 3)
    if len(_basis_cache) >= _BASIS_CACHE_MESHES:
        _basis_cache.clear()
    vertices = mesh_arrays.vertex_positions(obj.data) if vertices is None else vertices
    kept = co.copy()
    kept.flags.writeable = False
    _basis_cache[_basis_id(obj)] = (vertices, kept)
    return co


def key_positions(obj, name):
    """The vertex positions of one shape key."""
    block = obj.data.shape_keys.key_blocks[name]
    co = np.empty(3 * len(block.data), np.float32)
    block.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def set_key_offset(obj, name, displacement, basis=None):
    basis = basis_positions(obj) if basis is None else basis
    set_key_positions(obj, name, basis + displacement)


def set_key_positions(obj, name, positions):
    """One key's coordinates, (N, 3) float32: the live slider's write."""
    block = obj.data.shape_keys.key_blocks[name]
    block.data.foreach_set("co", np.ascontiguousarray(positions, np.float32).ravel())
    obj.data.update()


def write_keys(obj, displacements):
    """displacements: {key name: (N, 3)}. Replaces the keys Hyojo made before, keeps every other key,
    keeps the values of keys that are rewritten, and returns the names in order."""
    basis = basis_positions(obj)
    return write_key_positions(obj, {name: basis + d for name, d in displacements.items()})


def write_key_positions(obj, positions):
    """positions: {key name: (N, 3) coordinates}; otherwise as write_keys."""
    if obj.data.shape_keys is None:
        obj.shape_key_add(name="Basis", from_mix=False)
    key = obj.data.shape_keys
    values = {}
    for name in hyojo_key_names(obj):
        values[name] = key.key_blocks[name].value
        if name not in positions:
            obj.shape_key_remove(key.key_blocks[name])
    for name, co in positions.items():
        block = key.key_blocks.get(name)
        if block is not None and name not in values:
            raise ValueError("the object already has a shape key %r that Hyojo did not make; rename it or "
                             "choose another naming preset" % name)
        if block is None:
            block = obj.shape_key_add(name=name, from_mix=False)
        block.data.foreach_set("co", np.ascontiguousarray(co, np.float32).ravel())
        block.value = values.get(name, 0.0)
    if list(key.get(TAG, ())) != list(positions):
        key[TAG] = list(positions)
    obj.data.update()
    return list(positions)


def remove_keys(obj):
    key = obj.data.shape_keys
    if key is None:
        return 0
    names = hyojo_key_names(obj)
    for name in names:
        obj.shape_key_remove(key.key_blocks[name])
    if obj.data.shape_keys is not None and TAG in obj.data.shape_keys:
        del obj.data.shape_keys[TAG]
    return len(names)
