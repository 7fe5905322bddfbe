"""hyojo.blender.shape_keys through the operators: a second apply replaces only Hyojo's keys, and
removing them leaves the artist's own."""
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import face_object  # noqa: E402


def test_second_apply_replaces_only_hyojo_keys(scene, mesh_db):
    # Undo needs a window: blender_tests/test_blender_classes.py checks it under Xvfb.
    obj = face_object(mesh_db)
    obj.shape_key_add(name="Basis")
    mine = obj.shape_key_add(name="my_blink")
    mine.data[0].co = (1.0, 2.0, 3.0)
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    assert names.count("a") == 1 and len(names) == 2 + 7 + 1 and "my_blink" in names   # and Hyojo's blink
    assert tuple(obj.data.shape_keys.key_blocks["my_blink"].data[0].co) == (1.0, 2.0, 3.0)
    assert bpy.ops.hyojo.remove_expression_keys() == {"FINISHED"}
    assert [k.name for k in obj.data.shape_keys.key_blocks] == ["Basis", "my_blink"]
