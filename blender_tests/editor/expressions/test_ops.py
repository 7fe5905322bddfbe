"""The Expressions operators: keys under each naming preset."""
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import face_object  # noqa: E402
from hyojo.core.naming import BLINK_NAMES, PRESETS  # noqa: E402


@pytest.mark.parametrize("preset", ["hyojo", "vrm", "mmd"])
def test_naming_presets(scene, mesh_db, preset):
    obj = face_object(mesh_db)
    obj.hyojo.naming = preset
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    assert names == ["Basis"] + list(PRESETS[preset].values()) + [BLINK_NAMES[preset]]


def test_remove_hyojo_keys_takes_the_speech_strips_along(scene, model_path, mesh_db):
    import hyojo.api as api
    from hyojo.blender import speech_keys
    obj = face_object(mesh_db)
    api.add_expression_shape_keys(obj, api.load_model(model_path))
    api.animate_text(obj, "あいうえお", start_frame=10)
    assert bpy.ops.hyojo.remove_expression_keys() == {"FINISHED"}
    assert not speech_keys.utterance_strips(obj.data.shape_keys)
    assert not [a for a in bpy.data.actions if speech_keys.UTTERANCE_TAG in a]
