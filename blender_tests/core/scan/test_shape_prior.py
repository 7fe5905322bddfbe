"""hyojo.core.scan.shape_prior on simulated scans: the identity prior (a morphable model's modes) and
the expression blendshapes (ICT-FaceKit's 53) that registration may fit, and their file readers."""
import json
import os

import numpy as np
import pytest

from hyojo import cli
from hyojo.core.errors import HyojoError
from hyojo.core.meshio import read_mesh
from hyojo.core.scan.registration import read_landmarks, register_files, register_tracked
from hyojo.core.scan.shape_prior import read_blendshapes, read_shape_prior

from .scans import MM_PER_CM, face_sample, in_face_frame, scan_file, seen_by, template_args, truth_of

PRIOR_MODES = 30       # of the 100 the scans are made from: the prior cannot fit them exactly


@pytest.fixture(scope="module")
def template(scan_db_dir):
    return (read_mesh(os.path.join(scan_db_dir, "template.obj")),
            read_landmarks(os.path.join(scan_db_dir, "template.landmarks.json")))


def _error_vs_truth(result, scan_path):
    """Mean and 95th percentile error (mm) against the truth over the face vertices the scan saw."""
    sample = truth_of(scan_path)["truth_vertices"][face_sample()]
    seen = seen_by(scan_path, sample)
    e = np.linalg.norm(result["vertices"][face_sample()] - sample, axis=1)[seen] * MM_PER_CM
    return e.mean(), np.percentile(e, 95)


def test_prior_reduces_the_neutrals_sliding(scan_db_dir, template, face_pack_path):
    mesh, landmarks = template
    prior = read_shape_prior(face_pack_path, mesh.vertex_count, landmarks[2], PRIOR_MODES)
    path = scan_file(scan_db_dir, "neutral")
    plain = register_files(mesh, landmarks, path)
    with_prior = register_files(mesh, landmarks, path, shape_prior=prior)
    (m0, p0), (m1, p1) = _error_vs_truth(plain, path), _error_vs_truth(with_prior, path)
    # The prior about halves both the mean and the 95th-percentile error on this scan (from some 1.3 /
    # 3.3 mm to 0.6 / 1.4 mm): the bounds ask for that, with room for the landmark noise.
    assert m1 < 0.55 * m0 and p1 < 0.5 * p0, (m0, p0, m1, p1)
    assert m1 < 0.7, m1
    assert with_prior["shape_prior_weights"].shape == (PRIOR_MODES,) and plain["shape_prior_weights"] is None
    assert with_prior["report"]["mean_distance_mm"] < 0.2  # still on the scan
    # a lower prior weight lets the weights stray further from the mean face
    loose = read_shape_prior(face_pack_path, mesh.vertex_count, landmarks[2], PRIOR_MODES, weight=0.01)
    loose_weights = register_files(mesh, landmarks, path, shape_prior=loose)["shape_prior_weights"]
    assert np.linalg.norm(loose_weights) > 1.1 * np.linalg.norm(with_prior["shape_prior_weights"])


def _write_prior(path, mean, modes, **extra):
    np.savez(path, neutral=mean, identity_modes=modes, **extra)
    return str(path)


def test_reader_checks_and_converts(tmp_path):
    mean, modes = np.zeros((5, 3), np.float32), np.ones((4, 5, 3), np.float32)
    good = _write_prior(tmp_path / "p.npz", mean, modes, units="cm", sd=np.arange(1, 5, dtype=np.float32))
    prior = read_shape_prior(good, 5, "mm", modes=2)
    assert prior.modes.shape == (2, 5, 3) and prior.modes.flags.c_contiguous
    assert np.allclose(prior.modes[1], 20.0)  # sd 2, cm -> mm
    flat = read_shape_prior(_write_prior(tmp_path / "f.npz", mean, modes.reshape(4, 15)), 5)
    assert flat.modes.shape == (4, 5, 3)
    assert prior.native_options()["shape_prior_weight"] == 1.0
    assert read_shape_prior(good, 5, weight=0.1).native_options()["shape_prior_weight"] == 0.1
    cases = {
        "has 5 vertices but the template has 6": (good, 6, {}),
        "asked for 9 modes": (good, 5, {"modes": 9}),
        "not a readable .npz": (str(tmp_path / "x.json"), 5, {}),
        "not found": (str(tmp_path / "missing.npz"), 5, {}),
        "NaN": (_write_prior(tmp_path / "n.npz", mean, np.full((1, 5, 3), np.nan, np.float32)), 5, {}),
        "'identity_modes' or 'modes'": (str(tmp_path / "k.npz"), 5, {}),
        "weight must be a number above 0": (good, 5, {"weight": 0.0}),
    }
    (tmp_path / "x.json").write_text("{}")
    np.savez(tmp_path / "k.npz", neutral=mean)
    for words, (path, count, kwargs) in cases.items():
        with pytest.raises(HyojoError) as error:
            read_shape_prior(path, count, "cm", **kwargs)
        assert words in str(error.value) and os.path.basename(path) in str(error.value), str(error.value)


def test_cli_register_with_a_prior(scan_db_dir, tmp_path, capsys, face_pack_path):
    base = ["register", *template_args(scan_db_dir), "--scan", scan_file(scan_db_dir, "neutral"),
            "--out", str(tmp_path / "n.obj")]
    bad = tmp_path / "small.npz"
    _write_prior(bad, np.zeros((10, 3), np.float32), np.zeros((1, 10, 3), np.float32))
    assert cli.main(base + ["--shape-prior", str(bad)]) == 2
    assert "small.npz" in capsys.readouterr().err and not (tmp_path / "n.obj").exists()
    assert cli.main(base + ["--shape-prior-modes", "5"]) == 2  # needs --shape-prior
    assert cli.main(base + ["--shape-prior-weight", "0.5"]) == 2
    assert "--shape-prior-weight goes with --shape-prior" in capsys.readouterr().err
    assert cli.main(base + ["--shape-prior", face_pack_path, "--shape-prior-modes", "10",
                            "--shape-prior-weight", "0.5"]) == 0
    assert read_mesh(tmp_path / "n.obj").vertex_count == 13294


# ---- expression blendshapes, fitted while tracking ------------------------------------------------

def _motion_error(vertices, neutral_vertices, scan_path, neutral_path):
    """Mean error (mm) of the registered motion from the neutral against the true one, over the face
    vertices both scans saw."""
    truth, truth_n = truth_of(scan_path), truth_of(neutral_path)
    sample = face_sample()
    true_points, true_neutral = truth["truth_vertices"][sample], truth_n["truth_vertices"][sample]
    seen = seen_by(scan_path, true_points) & seen_by(neutral_path, true_neutral)
    true = in_face_frame(true_points, truth) - in_face_frame(true_neutral, truth_n)
    got = in_face_frame(vertices[sample], truth) - in_face_frame(neutral_vertices[sample], truth_n)
    return np.linalg.norm(got - true, axis=1)[seen].mean()


def test_blendshapes_make_the_tracked_motion_truer(scan_db_dir, template, tmp_path, face_pack_path):
    """`register --neutral-scan --blendshapes` against plain tracking, on s000's "a" (open mouth)."""
    template, template_landmarks = template
    neutral_path, scan_path = scan_file(scan_db_dir, "neutral"), scan_file(scan_db_dir, "a")
    plain, neutral = register_tracked(template, template_landmarks, scan_path, None, neutral_path)
    out, report = tmp_path / "a.obj", tmp_path / "a.json"
    assert cli.main(["register", *template_args(scan_db_dir), "--scan", scan_path, "--neutral-scan", neutral_path,
                     "--blendshapes", face_pack_path, "--out", str(out), "--report", str(report)]) == 0
    fitted = read_mesh(str(out)).vertices
    e_plain = _motion_error(plain["vertices"], neutral["vertices"], scan_path, neutral_path)
    e_fitted = _motion_error(fitted, neutral["vertices"], scan_path, neutral_path)
    assert e_fitted < 0.6 * e_plain and e_fitted < 0.4, (e_plain, e_fitted)
    weights = json.loads(report.read_text())["blendshape_weights"]
    truth = truth_of(scan_path)
    true_weights = dict(zip((str(n) for n in truth["expression_names"]), truth["expression_weights"]))
    # "a" opens the jaw: the largest fitted weight, close to the generator's
    assert len(weights) == 53 and max(weights, key=weights.get) == "jawOpen", weights
    assert abs(weights["jawOpen"] - true_weights["jawOpen"]) < 0.1, (weights["jawOpen"], true_weights["jawOpen"])
    assert plain["expression_weights"] is None


def test_blendshapes_need_a_neutral_to_track_from(scan_db_dir, tmp_path, capsys, face_pack_path):
    code = cli.main(["register", *template_args(scan_db_dir), "--scan", scan_file(scan_db_dir, "a"),
                     "--blendshapes", face_pack_path, "--out", str(tmp_path / "a.obj")])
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
