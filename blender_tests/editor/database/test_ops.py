"""The Database operators: import a subject's meshes with landmark empties, save moved landmarks."""
import os

import pytest

bpy = pytest.importorskip("bpy")

from hyojo.core.model.database import read_landmarks_json  # noqa: E402


def test_import_database_and_save_moved_landmarks(scene, mesh_db_dir, tmp_path):
    import shutil
    db = tmp_path / "db"
    shutil.copytree(mesh_db_dir, db)
    scene.hyojo.database_dir = str(db)
    assert bpy.ops.hyojo.import_database(subject="s002") == {"FINISHED"}
    obj = bpy.data.objects["s002_a"]
    assert len(obj.data.vertices) == 13294 and obj.users_collection[0].name == "s002"
    empties = {c["hyojo_landmark"]: c for c in obj.children if "hyojo_landmark" in c}
    assert {"pupil_left", "glabella", "lm30"} <= set(empties)
    empties["lm30"].location.z += 0.5
    bpy.context.view_layer.objects.active = obj
    bpy.context.view_layer.update()
    assert bpy.ops.hyojo.save_landmarks() == {"FINISHED"}
    saved, units = read_landmarks_json(str(db / "s002" / "a.landmarks.json"))
    original, _ = read_landmarks_json(os.path.join(mesh_db_dir, "s002", "a.landmarks.json"))
    assert units == "cm"
    assert abs(saved["lm30"][2] - original["lm30"][2] - 0.5) < 1e-4
    assert abs(saved["glabella"][0] - original["glabella"][0]) < 1e-4
