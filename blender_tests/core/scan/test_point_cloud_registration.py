"""Point clouds registered straight from the scanner: the corpus's range scan with its faces
dropped, as a binary PLY without faces and as XYZRGB text, lands on the ground truth as closely as
the meshed scan does, with its colours; alone and tracked from the subject's neutral."""
import json

import numpy as np

from hyojo import cli
from hyojo.core.meshio import read_mesh
from point_clouds import as_point_cloud

from .scans import FACE, MM_PER_CM, scan_file, template_args, truth_of


def _median_error_mm(path, truth_path):
    truth = truth_of(truth_path)["truth_vertices"]
    return float(np.median(np.linalg.norm(read_mesh(path).vertices[FACE] - truth[FACE], axis=1)) * MM_PER_CM)


def test_a_ply_point_cloud_registers_like_its_mesh(scan_db_dir, tmp_path):
    mesh_scan = scan_file(scan_db_dir, "a")
    cloud = as_point_cloud(mesh_scan, tmp_path / "a", "ply")
    assert read_mesh(cloud).face_count == 0
    errors = {}
    for name, scan in (("mesh", mesh_scan), ("cloud", cloud)):
        out, report = tmp_path / (name + ".obj"), tmp_path / (name + ".json")
        assert cli.main(["register", *template_args(scan_db_dir), "--scan", scan, "--out", str(out),
                         "--report", str(report)]) == 0
        assert json.loads(report.read_text())["mean_distance_mm"] < 0.2
        assert read_mesh(out).colors is not None
        errors[name] = _median_error_mm(out, mesh_scan)
    # Point-to-plane on fitted planes matches the mesh's triangles to within a tenth.
    assert errors["cloud"] < 1.1 * errors["mesh"] + 0.05, errors
    # The nearest point's colour against the triangle's blend: the same but where a vertex landed
    # on the other side of a colour edge (lips, brows).
    difference = np.abs(read_mesh(tmp_path / "cloud.obj").colors - read_mesh(tmp_path / "mesh.obj").colors).max(axis=1)
    assert np.median(difference) < 0.01 and difference.mean() < 0.05, (np.median(difference), difference.mean())


def test_an_xyz_point_cloud_is_tracked_from_its_neutral(scan_db_dir, tmp_path):
    cloud = as_point_cloud(scan_file(scan_db_dir, "a"), tmp_path / "a", "xyz")
    neutral = as_point_cloud(scan_file(scan_db_dir, "neutral"), tmp_path / "neutral", "xyz")
    out, report = tmp_path / "a.obj", tmp_path / "a.json"
    assert cli.main(["register", *template_args(scan_db_dir), "--scan", cloud, "--neutral-scan", neutral,
                     "--out", str(out), "--report", str(report)]) == 0
    assert json.loads(report.read_text())["mean_distance_mm"] < 0.2
    # The meshed scan tracked the same way reaches a median below 2.0 mm (test_registration.py).
    assert _median_error_mm(out, scan_file(scan_db_dir, "a")) < 2.0
