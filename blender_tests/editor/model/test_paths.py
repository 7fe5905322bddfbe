"""Model files where the artist expects them: an unsaved .blend never builds into Blender's working
folder, '//' paths keep naming the same model after Save As elsewhere and after the .blend is
copied away, a missing model is said in the panel, and a slider's error reaches it."""
import os
import shutil

import pytest

bpy = pytest.importorskip("bpy")


def test_an_unsaved_blend_builds_nowhere_without_being_told_where(scene, tmp_path, mesh_db_dir, monkeypatch):
    from hyojo.blender.paths import absolute_path
    monkeypatch.chdir(tmp_path)
    assert not bpy.data.filepath and absolute_path("//face.hyojo") is None
    scene.hyojo.database_dir = mesh_db_dir
    scene.hyojo.model_path = "//face.hyojo"
    with pytest.raises(RuntimeError, match="Save the .blend first"):
        bpy.ops.hyojo.build_model()
    assert os.listdir(tmp_path) == []


def test_relative_model_paths_survive_save_as_and_a_copied_blend(scene, tmp_path, model_path):
    first, second, copied = (tmp_path / d for d in ("first", "second", "elsewhere/copied"))
    for folder in (first, second, copied):
        folder.mkdir(parents=True)
    shutil.copy(model_path, first / "face.hyojo")
    bpy.ops.wm.save_as_mainfile(filepath=str(first / "scene.blend"))
    scene = bpy.context.scene
    scene.hyojo.model_path = "//face.hyojo"
    bpy.ops.wm.save_as_mainfile(filepath=str(second / "scene.blend"))     # Save As elsewhere
    assert bpy.context.scene.hyojo.model_path == "//../first/face.hyojo"
    assert os.path.samefile(bpy.path.abspath(bpy.context.scene.hyojo.model_path), first / "face.hyojo")
    bpy.ops.wm.save_mainfile()
    shutil.copy(second / "scene.blend", copied / "scene.blend")           # copied by hand, model left behind
    bpy.ops.wm.open_mainfile(filepath=str(copied / "scene.blend"))
    s = bpy.context.scene.hyojo
    assert s.model_path != "//../first/face.hyojo"   # that names elsewhere/first now: rebased
    assert os.path.samefile(bpy.path.abspath(s.model_path), first / "face.hyojo") and s.model_loaded


def test_a_missing_model_is_said_with_a_locate_button(scene, tmp_path):
    from hyojo.editor.model.panel import _missing_model
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "scene.blend"))
    assert _missing_model("//gone.hyojo") == ("Model not found: gone.hyojo", "ERROR")
    bpy.ops.wm.read_homefile(use_empty=True)
    assert _missing_model("//face.hyojo")[1] == "INFO"


def test_a_slider_error_reaches_the_model_panel(keyed_face, tmp_path):
    scene = bpy.context.scene
    kept = scene.hyojo.model_path
    try:
        scene.hyojo.model_path = str(tmp_path / "moved.hyojo")
        keyed_face.hyojo.strength_a = 1.5
        assert "The a slider did nothing" in scene.hyojo.model_error and "moved.hyojo" in scene.hyojo.model_error
        scene.hyojo.model_path = kept
        keyed_face.hyojo.strength_a = 1.2
        assert scene.hyojo.model_error == ""
    finally:
        scene.hyojo.model_path = kept
