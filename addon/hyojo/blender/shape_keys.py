"""Hyojo's shape keys on an object: written with foreach_set, tagged, and only ever replacing our own.

The names of the keys Hyojo made are kept on the object's Key datablock (custom property
``hyojo_keys``), so the artist's own keys are never touched.
"""
import numpy as np

TAG = "hyojo_keys"


def hyojo_key_names(obj):
    key = obj.data.shape_keys
    if key is None or TAG not in key:
        return []
    return [n for n in key[TAG] if n in key.key_blocks]


def basis_positions(obj):
    """The reference (neutral) shape the expressions are offsets from."""
    key = obj.data.shape_keys
    source = key.reference_key.data if key is not None else obj.data.vertices
    co = np.empty(3 * len(source), np.float32)
    source.foreach_get("co", co)
    return co.reshape(-1, 3)


def key_positions(obj, name):
    """The vertex positions of one shape key."""
    block = obj.data.shape_keys.key_blocks[name]
    co = np.empty(3 * len(block.data), np.float32)
    block.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def set_key_offset(obj, name, displacement, basis=None):
    basis = basis_positions(obj) if basis is None else basis
    block = obj.data.shape_keys.key_blocks[name]
    block.data.foreach_set("co", (basis + displacement).ravel())
    obj.data.update()


def write_keys(obj, displacements):
    """displacements: {key name: (N, 3)}. Replaces the keys Hyojo made before, keeps every other key,
    keeps the values of keys that are rewritten, and returns the names in order."""
    if obj.data.shape_keys is None:
        obj.shape_key_add(name="Basis", from_mix=False)
    key = obj.data.shape_keys
    values = {}
    for name in hyojo_key_names(obj):
        values[name] = key.key_blocks[name].value
        if name not in displacements:
            obj.shape_key_remove(key.key_blocks[name])
    basis = basis_positions(obj)
    for name, d in displacements.items():
        block = key.key_blocks.get(name)
        if block is not None and name not in values:
            raise ValueError("the object already has a shape key %r that Hyojo did not make; rename it or "
                             "choose another naming preset" % name)
        if block is None:
            block = obj.shape_key_add(name=name, from_mix=False)
        block.data.foreach_set("co", (basis + d).ravel())
        block.value = values.get(name, 0.0)
    key[TAG] = list(displacements)
    obj.data.update()
    return list(displacements)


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
