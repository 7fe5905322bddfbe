"""Fixtures and helpers for the tests of the Blender layer (api/, blender/, editor/ here): the
add-on registered, a model without the held-out subject, and that subject's face as a mesh.
Each folder's conftest.py imports the fixtures; bpy is imported only inside them, so plain
Python still collects (and skips) those tests."""
import numpy as np
import pytest

HELD_OUT = "s011"
_built = {}


@pytest.fixture(scope="module")
def addon():
    import hyojo
    hyojo.register()
    yield hyojo
    hyojo.unregister()


@pytest.fixture(scope="session")
def model_path(tmp_path_factory, mesh_db):
    """A model of every subject but HELD_OUT, built once per session."""
    if "path" not in _built:
        from hyojo.core.model.model import build_model
        path = str(tmp_path_factory.mktemp("model") / "face.hyojo")
        build_model(mesh_db.without([HELD_OUT])).save(path)
        _built["path"] = path
    return _built["path"]


@pytest.fixture
def scene(addon, model_path):
    import bpy
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.context.scene.hyojo.model_path = model_path
    return bpy.context.scene


@pytest.fixture(scope="module")
def keyed_face(addon, model_path, mesh_db):
    """HELD_OUT's neutral with Hyojo's expression keys, in an empty scene, for a whole module."""
    import bpy
    import hyojo.api as api
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.context.scene.hyojo.model_path = model_path
    obj = face_object(mesh_db)
    api.add_expression_shape_keys(obj, api.load_model(model_path))
    return obj


def face_object(mesh_db, name="face", remesh=False):
    """HELD_OUT's neutral as a new active mesh object (subdivided and triangulated with remesh)."""
    import bmesh
    import bpy
    from hyojo.blender import mesh_arrays
    mesh = mesh_db.topology
    vertices = mesh_db.expression_mesh(HELD_OUT, "neutral")
    data = mesh_arrays.new_mesh(name, vertices, mesh.face_offsets, mesh.face_indices)
    if remesh:
        bm = bmesh.new()
        bm.from_mesh(data)
        bmesh.ops.subdivide_edges(bm, edges=bm.edges[:], cuts=1, use_grid_fill=True)
        bmesh.ops.triangulate(bm, faces=bm.faces[:])
        bm.to_mesh(data)
        bm.free()
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def keyed_sphere():
    """A UV sphere with Hyojo's (empty) expression keys, active in a new empty scene: what the
    panels and the speech keys need, without building a model."""
    import bpy
    from hyojo.blender.shape_keys import TAG
    from hyojo.core.expressions import LEARNT_EXPRESSIONS
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.mesh.primitive_uv_sphere_add()
    obj = bpy.context.active_object
    obj.shape_key_add(name="Basis")
    for name in LEARNT_EXPRESSIONS:
        obj.shape_key_add(name=name, from_mix=False)
    obj.data.shape_keys[TAG] = list(LEARNT_EXPRESSIONS)
    return obj


def key_positions(obj, name):
    block = obj.data.shape_keys.key_blocks[name]
    co = np.empty(3 * len(block.data), np.float32)
    block.data.foreach_get("co", co)
    return co.reshape(-1, 3)


METRES_PER_CM = 0.01


def true_landmarks(mesh_db_dir):
    """HELD_OUT's landmarks as the database wrote them (the database's frame, cm)."""
    import os
    from hyojo.core.model.database import read_landmarks_json
    truth, _ = read_landmarks_json(os.path.join(mesh_db_dir, HELD_OUT, "neutral.landmarks.json"))
    return {n: np.asarray(p, float) for n, p in truth.items()}


def artist_asset(mesh_db):
    """HELD_OUT's neutral remeshed (subdivided, triangulated), turned so that Z is up and the face
    looks along -Y as well as tilted, in metres and far from the origin; returns (object, pose)."""
    from hyojo.core.sample.heads import random_rotation
    obj = face_object(mesh_db, remesh=True)
    r = random_rotation(np.random.default_rng(7))
    t = np.array([3.0, -2.0, 1.5])
    co = np.empty(3 * len(obj.data.vertices))
    obj.data.vertices.foreach_get("co", co)
    obj.data.vertices.foreach_set("co", (METRES_PER_CM * co.reshape(-1, 3) @ r.T + t).ravel())
    obj.data.update()
    return obj, lambda p: METRES_PER_CM * np.asarray(p) @ r.T + t


def scene_settings(scene, obj):
    """Every scene setting a render could touch, as plain values."""
    import bpy
    r = scene.render
    return {"frames": (scene.frame_start, scene.frame_end, scene.frame_current),
            "resolution": (r.resolution_x, r.resolution_y, r.resolution_percentage), "fps": (r.fps, r.fps_base),
            "engine": r.engine, "filepath": r.filepath, "format": r.image_settings.file_format,
            "camera": scene.camera.name if scene.camera else None, "world": scene.world and scene.world.name,
            "materials": [m.name if m else None for m in obj.data.materials],
            "objects": sorted(o.name for o in bpy.data.objects),
            "collections": sorted(c.name for c in bpy.data.collections),
            "actions": sorted(a.name for a in bpy.data.actions), "dirty": bpy.data.is_dirty,
            "stamp": {p.identifier: _plain(getattr(r, p.identifier)) for p in r.bl_rna.properties
                      if p.identifier.startswith(("use_stamp", "stamp_"))}}   # a contact sheet's labels use them


def _plain(value):
    """An RNA value comparable after the fact (a colour array as a tuple)."""
    return value if isinstance(value, (bool, int, float, str)) else tuple(value)
