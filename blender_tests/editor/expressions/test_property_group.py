"""The per-object expression settings: a strength slider rewrites its key live."""
import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import face_object, key_positions  # noqa: E402
from hyojo.blender import shape_keys  # noqa: E402


def test_strength_slider_updates_the_key(scene, mesh_db):
    obj = face_object(mesh_db)
    bpy.ops.hyojo.add_expression_keys()
    basis = shape_keys.basis_positions(obj)
    before = key_positions(obj, "a") - basis
    obj.hyojo.strength_a = 2.0
    after = key_positions(obj, "a") - basis
    assert np.abs(after - before).max() > 1e-3
    obj.hyojo.strength_a = 1.0
    np.testing.assert_allclose(key_positions(obj, "a") - basis, before, atol=1e-5)
