"""Registration with a shape prior (identity modes in the template's topology) on a simulated scan."""
import os

import numpy as np
import pytest

from hyojo import cli
from hyojo.core.errors import HyojoError
from hyojo.core.meshio import read_mesh
from hyojo.core.scan.registration import read_landmarks, register_files
from hyojo.core.scan.shape_prior import read_shape_prior

ICT_MODEL = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), os.pardir,
                         "shared", "corpus", "ict_face_model.npz")
FACE = slice(0, 9409)  # the ICT face region
PRIOR_MODES = 30       # of the 100 the scans are made from: the prior cannot fit them exactly


@pytest.fixture(scope="module")
def template(scan_db_dir):
    return (read_mesh(os.path.join(scan_db_dir, "template.obj")),
            read_landmarks(os.path.join(scan_db_dir, "template.landmarks.json")))


def _error_vs_truth(result, scan_path):
    truth = np.load(scan_path[:-4] + ".truth.npz", allow_pickle=False)["truth_vertices"]
    scan = read_mesh(scan_path).vertices
    # Over the true face vertices the scan saw (a scan point within 2 mm); brute force on a subsample.
    sample = truth[FACE]
    seen = np.array([np.min(np.sum((scan - p) ** 2, axis=1)) for p in sample[::7]]) <= 0.2 ** 2
    e = np.linalg.norm(result["vertices"][FACE] - sample, axis=1)[::7][seen] * 10
    return e.mean(), np.percentile(e, 95)


def test_prior_reduces_the_neutrals_sliding(scan_db_dir, template):
    mesh, landmarks = template
    prior = read_shape_prior(ICT_MODEL, mesh.vertex_count, landmarks[2], PRIOR_MODES)
    path = os.path.join(scan_db_dir, "s000", "neutral.obj")
    plain = register_files(mesh, landmarks, path)
    with_prior = register_files(mesh, landmarks, path, shape_prior=prior)
    (m0, p0), (m1, p1) = _error_vs_truth(plain, path), _error_vs_truth(with_prior, path)
    # measured 1.31 / 3.30 mm plain, 0.61 / 1.36 mm with the prior (0.73 / 1.54 when the landmark
    # noise also warped the fitted face)
    assert m1 < 0.55 * m0 and p1 < 0.5 * p0, (m0, p0, m1, p1)
    assert m1 < 0.7, m1
    assert with_prior["shape_prior_weights"].shape == (PRIOR_MODES,) and plain["shape_prior_weights"] is None
    assert with_prior["report"]["mean_distance_mm"] < 0.2  # still on the scan
    # a lower prior weight lets the weights stray further from the mean face
    loose = read_shape_prior(ICT_MODEL, mesh.vertex_count, landmarks[2], PRIOR_MODES, weight=0.01)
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


def test_cli_register_with_a_prior(scan_db_dir, tmp_path, capsys):
    base = ["register", "--template", os.path.join(scan_db_dir, "template.obj"), "--template-landmarks",
            os.path.join(scan_db_dir, "template.landmarks.json"), "--scan",
            os.path.join(scan_db_dir, "s000", "neutral.obj"), "--out", str(tmp_path / "n.obj")]
    bad = tmp_path / "small.npz"
    _write_prior(bad, np.zeros((10, 3), np.float32), np.zeros((1, 10, 3), np.float32))
    assert cli.main(base + ["--shape-prior", str(bad)]) == 2
    assert "small.npz" in capsys.readouterr().err and not (tmp_path / "n.obj").exists()
    assert cli.main(base + ["--shape-prior-modes", "5"]) == 2  # needs --shape-prior
    assert cli.main(base + ["--shape-prior-weight", "0.5"]) == 2
    assert "--shape-prior-weight goes with --shape-prior" in capsys.readouterr().err
    assert cli.main(base + ["--shape-prior", ICT_MODEL, "--shape-prior-modes", "10",
                            "--shape-prior-weight", "0.5"]) == 0
    assert read_mesh(tmp_path / "n.obj").vertex_count == 13294
