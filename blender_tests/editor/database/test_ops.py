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


def test_point_cloud_scans_are_listed_and_imported_like_meshes(scene, scan_db_dir, tmp_path):
    """A raw-scan database whose scans are point clouds (a PLY without faces, XYZ text): the table
    shows them as present, and importing gives objects of their points."""
    import json
    import shutil
    from point_clouds import as_point_cloud
    db = tmp_path / "db"
    shutil.copytree(scan_db_dir, db)
    manifest = json.loads((db / "manifest.json").read_text())
    files = manifest["subjects"][0]["files"]
    for expression, kind in (("a", "ply"), ("u", "xyz")):
        cloud = as_point_cloud(db / files[expression], db / "s000" / ("%s_cloud" % expression), kind)
        files[expression] = os.path.relpath(cloud, db)
    (db / "manifest.json").write_text(json.dumps(manifest))
    scene.hyojo.database_dir = str(db)
    assert bpy.ops.hyojo.scan_database() == {"FINISHED"}
    rows = scene.hyojo.database_rows
    assert len(rows) == 1 and rows[0].present == rows[0].present[0] * 8  # all eight, clouds too
    assert bpy.ops.hyojo.import_database(subject="s000") == {"FINISHED"}
    for expression in ("a", "u"):
        obj = bpy.data.objects["s000_" + expression]
        assert len(obj.data.polygons) == 0 and len(obj.data.vertices) > 1000
        assert any("hyojo_landmark" in c for c in obj.children)
