"""Tracking with the template's expression blendshapes (ICT-FaceKit's 53) on a simulated scan."""
import json
import os

import numpy as np
import pytest

from hyojo import cli
from hyojo.core.errors import HyojoError
from hyojo.core.meshio import read_mesh
from hyojo.core.scan.registration import read_landmarks, register_tracked
from hyojo.core.scan.shape_prior import read_blendshapes

ICT_MODEL = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), os.pardir,
                         "shared", "corpus", "ict_face_model.npz")
FACE = slice(0, 9409)  # the ICT face region


def _face_frame(points, truth):
    """Scan-file coordinates -> the generator's face frame (its simulated pose undone), in mm."""
    return (np.asarray(points, float) - truth["t"]) @ truth["R"] / float(truth["scale"]) * 10.0


def _motion_error(vertices, neutral_vertices, scan_path, neutral_path):
    """Mean error (mm) of the registered motion from the neutral against the true one, over the face
    vertices both scans saw (a scan point within 2 mm; a subsample, brute force)."""
    truth = np.load(scan_path[:-4] + ".truth.npz", allow_pickle=False)
    truth_n = np.load(neutral_path[:-4] + ".truth.npz", allow_pickle=False)
    sample = slice(FACE.start, FACE.stop, 7)
    seen = np.ones(len(range(FACE.stop)[sample]), bool)
    for path, t in ((scan_path, truth), (neutral_path, truth_n)):
        scan = read_mesh(path).vertices
        seen &= np.array([np.min(np.sum((scan - p) ** 2, axis=1)) for p in t["truth_vertices"][sample]]) <= 0.2 ** 2
    true = _face_frame(truth["truth_vertices"][sample], truth) - _face_frame(truth_n["truth_vertices"][sample], truth_n)
    got = _face_frame(vertices[sample], truth) - _face_frame(neutral_vertices[sample], truth_n)
    return np.linalg.norm(got - true, axis=1)[seen].mean()


def test_blendshapes_make_the_tracked_motion_truer(scan_db_dir, tmp_path):
    """`register --neutral-scan --blendshapes` against plain tracking, on s000's "a" (open mouth)."""
    template = os.path.join(scan_db_dir, "template.obj")
    template_landmarks = os.path.join(scan_db_dir, "template.landmarks.json")
    neutral_path, scan_path = (os.path.join(scan_db_dir, "s000", x + ".obj") for x in ("neutral", "a"))
    plain, neutral = register_tracked(read_mesh(template), read_landmarks(template_landmarks), scan_path, None,
                                      neutral_path)
    out, report = tmp_path / "a.obj", tmp_path / "a.json"
    assert cli.main(["register", "--template", template, "--template-landmarks", template_landmarks, "--scan",
                     scan_path, "--neutral-scan", neutral_path, "--blendshapes", ICT_MODEL, "--out", str(out),
                     "--report", str(report)]) == 0
    fitted = read_mesh(str(out)).vertices
    e_plain = _motion_error(plain["vertices"], neutral["vertices"], scan_path, neutral_path)
    e_fitted = _motion_error(fitted, neutral["vertices"], scan_path, neutral_path)
    assert e_fitted < 0.6 * e_plain and e_fitted < 0.4, (e_plain, e_fitted)
    weights = json.loads(report.read_text())["blendshape_weights"]
    truth = np.load(scan_path[:-4] + ".truth.npz", allow_pickle=False)
    true_weights = dict(zip((str(n) for n in truth["expression_names"]), truth["expression_weights"]))
    # "a" opens the jaw: the largest fitted weight, close to the generator's
    assert len(weights) == 53 and max(weights, key=weights.get) == "jawOpen", weights
    assert abs(weights["jawOpen"] - true_weights["jawOpen"]) < 0.1, (weights["jawOpen"], true_weights["jawOpen"])
    assert plain["expression_weights"] is None


def test_blendshapes_need_a_neutral_to_track_from(scan_db_dir, tmp_path, capsys):
    code = cli.main(["register", "--template", os.path.join(scan_db_dir, "template.obj"), "--template-landmarks",
                     os.path.join(scan_db_dir, "template.landmarks.json"), "--scan",
                     os.path.join(scan_db_dir, "s000", "a.obj"), "--blendshapes", ICT_MODEL,
                     "--out", str(tmp_path / "a.obj")])
    assert code == 2 and "--neutral-scan" in capsys.readouterr().err
    assert not (tmp_path / "a.obj").exists()


def test_blendshape_reader_checks_and_converts(tmp_path):
    deltas = np.ones((3, 5, 3), np.float32)
    good = tmp_path / "b.npz"
    np.savez(good, expression_deltas=deltas, expression_names=np.array(["jawOpen", "smile", "pucker"]), units="cm")
    shapes = read_blendshapes(good, 5, "mm")
    assert shapes.deltas.shape == (3, 5, 3) and shapes.deltas.flags.c_contiguous and np.allclose(shapes.deltas, 10.0)
    assert shapes.names == ("jawOpen", "smile", "pucker")
    np.savez(tmp_path / "flat.npz", blendshapes=deltas.reshape(3, 15))
    flat = read_blendshapes(tmp_path / "flat.npz", 5)
    assert flat.deltas.shape == (3, 5, 3) and flat.names[2] == "shape 2"
    np.savez(tmp_path / "nan.npz", expression_deltas=np.full((1, 5, 3), np.nan, np.float32))
    np.savez(tmp_path / "names.npz", expression_deltas=deltas, expression_names=np.array(["one"]))
    np.savez(tmp_path / "none.npz", neutral=np.zeros((5, 3)))
    (tmp_path / "x.json").write_text("{}")
    cases = {
        "have 5 vertices but the template has 6": (good, 6),
        "NaN": (tmp_path / "nan.npz", 5),
        "has 1 names for 3 blendshapes": (tmp_path / "names.npz", 5),
        "'expression_deltas' or 'blendshapes'": (tmp_path / "none.npz", 5),
        "not a readable .npz": (tmp_path / "x.json", 5),
        "not found": (tmp_path / "missing.npz", 5),
    }
    for words, (path, count) in cases.items():
        with pytest.raises(HyojoError) as error:
            read_blendshapes(path, count, "cm")
        assert words in str(error.value) and os.path.basename(path) in str(error.value), str(error.value)
