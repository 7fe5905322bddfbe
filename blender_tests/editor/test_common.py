"""A failed operator's error is shown in the panel of the step that failed (and only there), wrapped
to the sidebar, with Error Details and a button to dismiss it; messages wrap at spaces, and
anywhere in Japanese."""
import pytest

bpy = pytest.importorskip("bpy")

import sidebar_layout  # noqa: E402  (blender_tests/, on sys.path as blender_scene is)


def panel_texts(context):
    """{panel's bl_idname: [every text it draws]} of the Hyojo panels."""
    return {panel.bl_idname: [c.text for c in sidebar_layout.checks(sidebar_layout.draw(panel, context))]
            for panel in sidebar_layout.hyojo_panels()}


def test_a_failed_step_shows_its_error_in_its_own_panel(addon, tmp_path):
    bpy.ops.wm.read_homefile(use_empty=True)
    missing = str(tmp_path / "nowhere" / "face.hyojo")
    with pytest.raises(RuntimeError):
        bpy.ops.hyojo.load_model(filepath=missing)
    texts = panel_texts(bpy.context)
    shown = [name for name, found in texts.items() if "Error Details" in found]
    assert shown == ["HYOJO_PT_model"]
    model_texts = " ".join(texts["HYOJO_PT_model"])
    assert "model file not found" in model_texts and "Dismiss Error" not in model_texts  # the X has no text
    bpy.ops.hyojo.dismiss_error()
    assert not any("Error Details" in found for found in panel_texts(bpy.context).values())
    assert missing in bpy.context.window_manager.hyojo_last_error  # the details dialog keeps it


def test_save_landmarks_sits_in_the_landmarks_panel_of_a_database_mesh(addon):
    from hyojo.blender.landmarks import set_landmarks
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.mesh.primitive_uv_sphere_add()
    obj = bpy.context.active_object
    set_landmarks(obj, {"pupil_right": (0.0, 0.0, 1.0)}, 0.1, obj.users_collection)
    assert "Save Landmarks" not in panel_texts(bpy.context)["HYOJO_PT_landmarks"]
    obj["hyojo_source"] = "/db/s001_neutral.obj"
    texts = panel_texts(bpy.context)
    assert "Save Landmarks" in texts["HYOJO_PT_landmarks"]
    assert "Save Landmarks" not in texts["HYOJO_PT_database"]


def test_messages_wrap_to_the_width_at_spaces_or_anywhere_in_japanese():
    from hyojo.editor.common import wrap_to_width
    assert wrap_to_width("the model file was not found", 12, len) == ["the model", "file was not", "found"]
    assert wrap_to_width("モデルファイルが見つかりません", 6, len) == ["モデルファイ", "ルが見つかり", "ません"]
    assert wrap_to_width("one\ntwo", 12, len) == ["one", "two"]
