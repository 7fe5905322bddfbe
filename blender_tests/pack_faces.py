"""Faces from the built-in face pack for the render tests (no ../shared needed): people drawn
from its identity modes, their eight expressions from its expression shapes, and a model of them."""
import numpy as np
import pytest

# The sample expressions as the pack's expression shapes (weights at strength 1); each person
# gets them scaled by 0.8-1.2, as real people differ in how wide they open.
RECIPES = {
    "a": {"jawOpen": 0.55, "mouthLowerDown_L": 0.3, "mouthLowerDown_R": 0.3, "mouthUpperUp_L": 0.1,
          "mouthUpperUp_R": 0.1},
    "i": {"jawOpen": 0.12, "mouthStretch_L": 0.5, "mouthStretch_R": 0.5, "mouthSmile_L": 0.2, "mouthSmile_R": 0.2},
    "u": {"jawOpen": 0.1, "mouthPucker": 0.7, "mouthFunnel": 0.3},
    "e": {"jawOpen": 0.3, "mouthStretch_L": 0.35, "mouthStretch_R": 0.35},
    "o": {"jawOpen": 0.4, "mouthFunnel": 0.6, "mouthPucker": 0.25},
    "smile_closed": {"mouthSmile_L": 0.7, "mouthSmile_R": 0.7, "cheekSquint_L": 0.3, "cheekSquint_R": 0.3},
    "smile_open": {"mouthSmile_L": 0.7, "mouthSmile_R": 0.7, "jawOpen": 0.3, "mouthUpperUp_L": 0.2,
                   "mouthUpperUp_R": 0.2},
}
IDENTITY_MODES = 20


def person(pack, seed):
    """Identity weights of one drawn person."""
    return np.random.default_rng(seed).normal(size=IDENTITY_MODES)


def skin(pack, identity, expressions=None):
    return pack.face(identity, expressions)[:pack.skin_vertex_count]


def pack_database(pack, subjects=6, seed=0):
    """A Database of `subjects` people x the eight expressions, in the pack's skin topology."""
    from hyojo.core.meshio import Mesh
    from hyojo.core.model.database import database_from_vertices
    rng = np.random.default_rng(seed)
    names = ["p%02d" % k for k in range(subjects)]
    vertices = {}
    for k, name in enumerate(names):
        w = person(pack, 1000 * seed + k)
        vertices[(name, "neutral")] = skin(pack, w)
        for expression, recipe in RECIPES.items():
            scale = rng.uniform(0.8, 1.2)
            vertices[(name, expression)] = skin(pack, w, {n: scale * x for n, x in recipe.items()})
    offsets, indices = pack.skin_faces()
    topology = Mesh(pack.vertices[:pack.skin_vertex_count], offsets, indices, None)
    return database_from_vertices("pack", names, vertices, topology, landmarks=pack.landmarks(pack.vertices))


NEW_PERSON = 99  # the seed of a person not in pack_database's people
_built = {}


@pytest.fixture(scope="session")
def pack():
    from hyojo.core.face_pack import load_face_pack
    return load_face_pack()


@pytest.fixture(scope="session")
def pack_model_path(tmp_path_factory, pack):
    """A model of pack_database's six people, built once per session."""
    if "path" not in _built:
        from hyojo.core.model.model import build_model
        path = str(tmp_path_factory.mktemp("pack_model") / "face.hyojo")
        build_model(pack_database(pack)).save(path)
        _built["path"] = path
    return _built["path"]


def pack_face_object(pack, name="face", expressions=None):
    """A person not in the model's database as a new active mesh object, Y-up as OBJ files are."""
    import math

    import bpy
    from hyojo.blender import mesh_arrays
    offsets, indices = pack.skin_faces()
    data = mesh_arrays.new_mesh(name, skin(pack, person(pack, NEW_PERSON), expressions), offsets, indices)
    obj = bpy.data.objects.new(name, data)
    obj.rotation_euler = (math.pi / 2, 0, 0)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    return obj


@pytest.fixture(scope="module")
def pack_face(addon, pack, pack_model_path):
    """The new person with Hyojo's expression keys from the pack model, in an empty scene."""
    import bpy
    import hyojo.api as api
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.context.scene.hyojo.model_path = pack_model_path
    obj = pack_face_object(pack)
    api.add_expression_shape_keys(obj, api.load_model(pack_model_path))
    return obj
