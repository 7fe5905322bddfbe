"""hyojo.core.scan.registration on simulated range scans (own topology, pose, noise): one scan from
the command line, expressions tracked from the subject's registered neutral, and whole scan
databases (failures listed, several subjects at a time bit for bit as one at a time)."""
import json
import os
import shutil
import threading

import numpy as np
import pytest

from hyojo import cli
from hyojo.core.errors import HyojoError
from hyojo.core.meshio import read_mesh
from hyojo.core.scan.registration import read_landmarks, register_database, register_files

from .scans import FACE, MM_PER_CM, in_face_frame, scan_file, template_args, truth_of


# ---- one scan, alone or tracked from the neutral -------------------------------------------------

def test_register_one_scan(scan_db_dir, tmp_path, capsys):
    out, report = tmp_path / "a.obj", tmp_path / "a.json"
    assert cli.main(["register", *template_args(scan_db_dir), "--scan", scan_file(scan_db_dir, "a"),
                     "--out", str(out), "--report", str(report)]) == 0
    registered = read_mesh(out)
    truth = truth_of(scan_file(scan_db_dir, "a"))["truth_vertices"]
    assert registered.vertex_count == len(truth) and registered.colors is not None
    r = json.loads(report.read_text())
    assert r["mean_distance_mm"] < 0.2 and r["landmark_mean_mm"] < 1.5
    # Against the ground truth over the face: a bound just above what registration reaches on this
    # scan, so that a loss of accuracy fails (the goal, 0.5 mm, is tighter still).
    error = np.linalg.norm(registered.vertices[FACE] - truth[FACE], axis=1) * MM_PER_CM
    assert np.median(error) < 2.5, np.median(error)


def test_failed_scans_are_listed_and_no_model_written(scan_db_dir, tmp_path, capsys):
    db = tmp_path / "db"
    shutil.copytree(scan_db_dir, db)
    os.remove(db / "s000" / "u.landmarks.json")
    with open(db / "manifest.json") as f:
        manifest = json.load(f)
    files = manifest["subjects"][0]["files"]
    manifest["subjects"][0]["files"] = {e: p for e, p in files.items() if e in ("neutral", "u")}
    (db / "manifest.json").write_text(json.dumps(manifest))
    out = tmp_path / "m.hyojo"
    assert cli.main(["build-model", "--db", str(db), *template_args(str(db)), "--out", str(out), "--quiet"]) == 2
    message = capsys.readouterr().err
    assert "s000/u" in message and "landmarks" in message and not out.exists()


def test_register_tracked_from_the_neutral(scan_db_dir, tmp_path):
    out, report = tmp_path / "a.obj", tmp_path / "a.json"
    scan, neutral_scan = ["--scan", scan_file(scan_db_dir, "a")], ["--neutral-scan", scan_file(scan_db_dir, "neutral")]
    args = ["register", *template_args(scan_db_dir), *scan, *neutral_scan]
    assert cli.main(args + ["--out", str(out), "--report", str(report)]) == 0
    truth = truth_of(scan_file(scan_db_dir, "a"))["truth_vertices"]
    error = np.linalg.norm(read_mesh(out).vertices[FACE] - truth[FACE], axis=1) * MM_PER_CM
    assert np.median(error) < 2.0, np.median(error)
    assert json.loads(report.read_text())["mean_distance_mm"] < 0.2
    # In the neutral's landmark frame the forehead, which hardly moves for "a", stays on the
    # neutral's far better than an independent registration in its own landmark frame does.
    def normalized(extra, name):
        path = tmp_path / name
        assert cli.main(["register", *template_args(scan_db_dir), "--out", str(path), "--frame",
                         "normalized"] + extra) == 0
        return read_mesh(path).vertices

    neutral = normalized(["--scan", scan_file(scan_db_dir, "neutral")], "n.obj")
    tracked = normalized(scan + neutral_scan, "t.obj")
    alone = normalized(scan, "i.obj")
    template = read_mesh(os.path.join(scan_db_dir, "template.obj")).vertices
    forehead = np.nonzero((template[FACE, 1] > template[FACE, 1].max() - 6.0))[0]
    moved = {k: np.median(np.linalg.norm(v[forehead] - neutral[forehead], axis=1)) * MM_PER_CM
             for k, v in (("tracked", tracked), ("alone", alone))}
    assert moved["tracked"] < 0.6 * moved["alone"] and moved["tracked"] < 1.2, moved
    assert cli.main(args + ["--out", str(out), "--neutral-landmarks", str(tmp_path / "none.json")]) == 2


def test_jobs_needs_scans_to_register(mesh_db_dir, tmp_path, capsys):
    out = tmp_path / "m.hyojo"
    assert cli.main(["build-model", "--db", mesh_db_dir, "--out", str(out), "--jobs", "2", "--quiet"]) == 2
    assert "--jobs is for registering raw scans, and %s holds registered meshes" % mesh_db_dir \
        in capsys.readouterr().err and not out.exists()


def test_tracked_expression_displacement_beats_independent_registration(scan_db_dir):
    template = read_mesh(os.path.join(scan_db_dir, "template.obj"))
    template_landmarks = read_landmarks(os.path.join(scan_db_dir, "template.landmarks.json"))
    files = {e: os.path.join(scan_db_dir, "s000", e + ".obj") for e in ("neutral", "a")}
    truth = {e: truth_of(p) for e, p in files.items()}
    neutral = register_files(template, template_landmarks, files["neutral"])
    independent = register_files(template, template_landmarks, files["a"])
    tracked = register_files(template, template_landmarks, files["a"], initial_vertices=neutral["vertices_normalized"])

    true_motion = (in_face_frame(truth["a"]["truth_vertices"], truth["a"])
                   - in_face_frame(truth["neutral"]["truth_vertices"], truth["neutral"]))[FACE]
    start = in_face_frame(neutral["vertices"], truth["neutral"])[FACE]

    def motion_error(result):
        motion = in_face_frame(result["vertices"], truth["a"])[FACE] - start
        return np.linalg.norm(motion - true_motion, axis=1)

    # Where the jaw opens the true motion is several mm; compare over the whole face region.
    e_independent, e_tracked = motion_error(independent), motion_error(tracked)
    assert e_tracked.mean() < 0.75 * e_independent.mean(), (e_tracked.mean(), e_independent.mean())
    assert e_tracked.mean() < 1.5, e_tracked.mean()
    # The start shape was re-posed on the scan by a small rigid motion (its frame came from other,
    # noisy landmarks), and the fit to the scan is as close as an independent registration's.
    assert np.linalg.det(np.asarray(tracked["initial_alignment"]["R"])) > 0.999
    assert tracked["report"]["mean_distance_mm"] < 0.2


# ---- whole scan databases ------------------------------------------------------------------------

@pytest.fixture
def two_subject_db(scan_db_dir, tmp_path):
    """s000's neutral and "a", and a second subject made of the same files with "u" added, whose
    landmarks are missing (a failure in the middle of a parallel run)."""
    db = tmp_path / "db"
    shutil.copytree(scan_db_dir, db)
    shutil.copytree(db / "s000", db / "s001")
    (db / "s001" / "u.landmarks.json").unlink()
    manifest = json.loads((db / "manifest.json").read_text())
    first = manifest["subjects"][0]
    keep = {"s000": ("neutral", "a"), "s001": ("neutral", "a", "u")}
    manifest["subjects"] = [dict(first, id=name, files={e: "%s/%s.obj" % (name, e) for e in expressions})
                            for name, expressions in keep.items()]
    (db / "manifest.json").write_text(json.dumps(manifest))
    return db


def test_two_jobs_register_exactly_as_one(two_subject_db):
    db = two_subject_db
    caller = threading.get_ident()
    runs = {}
    for jobs in (1, 2):
        calls = []
        runs[jobs] = register_database(db, db / "template.obj", db / "template.landmarks.json", skip_failed=True,
                                       progress=lambda f, text: calls.append((f, text, threading.get_ident())),
                                       jobs=jobs)
        # One step per scan, in order, and always from the calling thread (Blender's progress bar).
        assert [round(f, 3) for f, _, _ in calls] == [0.2, 0.4, 0.6, 0.8, 1.0]
        assert {thread for _, _, thread in calls} == {caller}
        assert sum("failed" in text for _, text, _ in calls) == 1
    (db1, reports1, failures1), (db2, reports2, failures2) = runs[1], runs[2]
    assert list(failures1) == list(failures2) == [("s001", "u")] and "landmarks" in failures2[("s001", "u")]
    assert sorted(reports1) == sorted(reports2)
    assert np.array_equal(db1.neutrals, db2.neutrals) and np.array_equal(db1.expressions, db2.expressions)
    # The second subject is the first one's files: the same registration.
    assert np.array_equal(db2.neutrals[0], db2.neutrals[1])


def test_bad_job_count_is_refused(two_subject_db):
    db = two_subject_db
    with pytest.raises(HyojoError, match="jobs"):
        register_database(db, db / "template.obj", db / "template.landmarks.json", jobs=0)
