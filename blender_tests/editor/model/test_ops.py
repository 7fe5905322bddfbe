"""The Model operators: load and reload with the .blend, Build Model on a raw-scan database (rows
marked registered or failed), and a bad prior file named with nothing written."""
import os

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")


def test_model_reloads_when_the_blend_opens(scene, mesh_db, tmp_path, model_path):
    bpy.ops.hyojo.load_model(filepath=model_path)
    assert scene.hyojo.model_loaded and scene.hyojo.model_subjects == 11
    path = str(tmp_path / "scene.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    assert bpy.context.scene.hyojo.model_loaded and bpy.context.scene.hyojo.model_subjects == 11


def test_scan_database_is_registered_and_marked(scene, scan_db_dir, tmp_path):
    """A raw-scan database: Build Model registers every scan onto the manifest's template first
    and marks each as registered (R) or failed (F) in the database table."""
    import shutil
    db = tmp_path / "scans"
    shutil.copytree(scan_db_dir, db)
    import json as _json
    manifest = _json.loads((db / "manifest.json").read_text())
    # Two more subjects (copies of the same person's scans) so that a model can be built.
    for sid in ("s001", "s002"):
        shutil.copytree(db / "s000", db / sid)
        manifest["subjects"].append(_json.loads(_json.dumps(manifest["subjects"][0]).replace("s000", sid)))
    (db / "manifest.json").write_text(_json.dumps(manifest))
    os.remove(db / "s000" / "o.landmarks.json")  # this scan must fail
    s = scene.hyojo
    s.database_dir = str(db)
    s.model_path = str(tmp_path / "scan.hyojo")
    s.skip_failed = True
    assert bpy.ops.hyojo.scan_database() == {"FINISHED"}
    assert bpy.ops.hyojo.build_model() == {"FINISHED"}
    flags = {row.name: row.present for row in s.database_rows}
    assert flags["s000"] == "RRRRRFRR" and flags["s001"] == flags["s002"] == "RRRRRRRR", flags
    assert (tmp_path / "scan.hyojo").exists() and s.model_subjects == 3


@pytest.mark.parametrize("field, arrays", [
    ("shape_prior", {"neutral": (10, 3), "identity_modes": (2, 10, 3)}),
    ("blendshapes", {"expression_deltas": (4, 10, 3)}),
])
def test_bad_prior_file_is_named_and_nothing_is_written(scene, scan_db_dir, tmp_path, field, arrays):
    """Build Model on a scan database with a shape prior or blendshapes of the wrong topology: the
    error names the file, no scan is marked and no model file appears."""
    bad = tmp_path / ("wrong_topology_%s.npz" % field)
    np.savez(bad, **{name: np.zeros(shape, np.float32) for name, shape in arrays.items()})
    s = scene.hyojo
    s.database_dir = scan_db_dir
    s.model_path = str(tmp_path / "prior.hyojo")
    s.shape_prior = s.blendshapes = ""
    setattr(s, field, str(bad))
    assert bpy.ops.hyojo.scan_database() == {"FINISHED"}
    before = [row.present for row in s.database_rows]
    with pytest.raises(RuntimeError, match=bad.name):
        bpy.ops.hyojo.build_model()
    assert [row.present for row in s.database_rows] == before and not (tmp_path / "prior.hyojo").exists()
