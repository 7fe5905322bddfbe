"""Scan registration from the command line on a simulated range scan (own topology, pose, noise)."""
import json
import os
import shutil

import numpy as np
import pytest

from hyojo import cli
from hyojo.core.meshio import read_mesh



@pytest.fixture
def scan_db(scan_db_dir):
    return scan_db_dir


def test_register_one_scan(scan_db, tmp_path, capsys):
    out, report = tmp_path / "a.obj", tmp_path / "a.json"
    assert cli.main(["register", "--template", os.path.join(scan_db, "template.obj"), "--template-landmarks",
                     os.path.join(scan_db, "template.landmarks.json"), "--scan", os.path.join(scan_db, "s000", "a.obj"),
                     "--out", str(out), "--report", str(report)]) == 0
    registered = read_mesh(out)
    truth = np.load(os.path.join(scan_db, "s000", "a.truth.npz"), allow_pickle=False)["truth_vertices"]
    assert registered.vertex_count == len(truth) and registered.colors is not None
    r = json.loads(report.read_text())
    assert r["mean_distance_mm"] < 0.2 and r["landmark_mean_mm"] < 1.5
    # Against the ground truth over the face (the accuracy target of 0.5 mm is not met yet; this
    # guards what registration achieves today).
    error = np.linalg.norm(registered.vertices[:9409] - truth[:9409], axis=1) * 10
    assert np.median(error) < 2.5, np.median(error)


def test_failed_scans_are_listed_and_no_model_written(scan_db, tmp_path, capsys):
    db = tmp_path / "db"
    shutil.copytree(scan_db, db)
    os.remove(db / "s000" / "u.landmarks.json")
    with open(db / "manifest.json") as f:
        manifest = json.load(f)
    manifest["subjects"][0]["files"] = {e: p for e, p in manifest["subjects"][0]["files"].items() if e in ("neutral", "u")}
    (db / "manifest.json").write_text(json.dumps(manifest))
    out = tmp_path / "m.hyojo"
    assert cli.main(["build-model", "--db", str(db), "--template", str(db / "template.obj"), "--template-landmarks",
                     str(db / "template.landmarks.json"), "--out", str(out), "--quiet"]) == 2
    message = capsys.readouterr().err
    assert "s000/u" in message and "landmarks" in message and not out.exists()


def test_register_tracked_from_the_neutral(scan_db, tmp_path):
    out, report = tmp_path / "a.obj", tmp_path / "a.json"
    args = ["register", "--template", os.path.join(scan_db, "template.obj"), "--template-landmarks",
            os.path.join(scan_db, "template.landmarks.json"), "--scan", os.path.join(scan_db, "s000", "a.obj"),
            "--neutral-scan", os.path.join(scan_db, "s000", "neutral.obj"), "--out", str(out), "--report", str(report)]
    assert cli.main(args) == 0
    truth = np.load(os.path.join(scan_db, "s000", "a.truth.npz"), allow_pickle=False)["truth_vertices"]
    error = np.linalg.norm(read_mesh(out).vertices[:9409] - truth[:9409], axis=1) * 10
    assert np.median(error) < 2.0, np.median(error)
    assert json.loads(report.read_text())["mean_distance_mm"] < 0.2
    # In the neutral's landmark frame the forehead, which hardly moves for "a", stays on the
    # neutral's far better than an independent registration in its own landmark frame does.
    def normalized(extra, name):
        path = tmp_path / name
        assert cli.main(["register", "--template", os.path.join(scan_db, "template.obj"), "--template-landmarks",
                         os.path.join(scan_db, "template.landmarks.json"), "--out", str(path), "--frame",
                         "normalized"] + extra) == 0
        return read_mesh(path).vertices

    neutral = normalized(["--scan", os.path.join(scan_db, "s000", "neutral.obj")], "n.obj")
    tracked = normalized(args[5:9], "t.obj")
    alone = normalized(args[5:7], "i.obj")
    template = read_mesh(os.path.join(scan_db, "template.obj")).vertices
    forehead = np.nonzero((template[:9409, 1] > template[:9409, 1].max() - 6.0))[0]
    moved = {k: np.median(np.linalg.norm(v[forehead] - neutral[forehead], axis=1)) * 10
             for k, v in (("tracked", tracked), ("alone", alone))}
    assert moved["tracked"] < 0.6 * moved["alone"] and moved["tracked"] < 1.2, moved
    assert cli.main(args[:-4] + ["--out", str(out), "--neutral-landmarks", str(tmp_path / "none.json")]) == 2


def test_jobs_needs_scans_to_register(scan_db, tmp_path, capsys):
    out = tmp_path / "m.hyojo"
    assert cli.main(["build-model", "--db", scan_db, "--out", str(out), "--jobs", "2", "--quiet"]) == 2
    assert "--jobs is for registering raw scans" in capsys.readouterr().err and not out.exists()
