"""The Expressions operators: keys under each naming preset."""
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import face_object  # noqa: E402
from hyojo.core.naming import PRESETS  # noqa: E402


@pytest.mark.parametrize("preset", ["hyojo", "vrm", "mmd"])
def test_naming_presets(scene, mesh_db, preset):
    obj = face_object(mesh_db)
    obj.hyojo.naming = preset
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    assert names == ["Basis"] + list(PRESETS[preset].values())
