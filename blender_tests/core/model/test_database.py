"""hyojo.core.model.database: plain folders and manifests load; bad databases and files each give a clear\nerror naming the file or subject, and no model is written."""
import json
import os
import shutil

import numpy as np
import pytest

from hyojo import cli
from hyojo.core.meshio import read_mesh, write_mesh

EXPRESSIONS = ["neutral", "a", "i", "u", "e", "o", "smile_closed", "smile_open"]


@pytest.fixture
def small_db(tmp_path, mesh_db_dir):
    """A plain SUBJECT_EXPRESSION folder with 3 subjects copied from the corpus database."""
    root = tmp_path / "db"
    root.mkdir()
    for s in ("s000", "s001", "s002"):
        for e in EXPRESSIONS:
            shutil.copy(os.path.join(mesh_db_dir, s, e + ".obj"), root / ("%s_%s.obj" % (s, e)))
    return root


def build_fails(db, tmp_path, capsys, *expected):
    out = tmp_path / "model.hyojo"
    assert cli.main(["build-model", "--db", str(db), "--out", str(out), "--quiet"]) == 1
    message = capsys.readouterr().err.strip().splitlines()[-1]
    for text in expected:
        assert text in message, message
    assert not out.exists()
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".tmp") or ".tmp-" in p]
    return message


def test_plain_folder_builds(small_db, tmp_path, capsys):
    out = tmp_path / "model.hyojo"
    assert cli.main(["build-model", "--db", str(small_db), "--out", str(out), "--quiet"]) == 0
    assert out.exists()


def test_different_vertex_counts(small_db, tmp_path, capsys):
    mesh = read_mesh(small_db / "s001_u.obj")
    write_mesh(small_db / "s001_u.obj", mesh.vertices[:-5])
    build_fails(small_db, tmp_path, capsys, "s001_u.obj", "13289 vertices", "13294")


def test_nan_coordinates(small_db, tmp_path, capsys):
    text = (small_db / "s002_o.obj").read_text().splitlines()
    text[5] = "v nan 0 0"
    (small_db / "s002_o.obj").write_text("\n".join(text) + "\n")
    build_fails(small_db, tmp_path, capsys, "s002_o.obj", "NaN")


def test_inf_coordinates(small_db, tmp_path, capsys):
    mesh = read_mesh(small_db / "s000_a.obj")
    v = mesh.vertices.copy()
    v[3, 1] = np.inf
    # The writer refuses non-finite data too, so put it in by hand.
    lines = (small_db / "s000_a.obj").read_text().splitlines()
    idx = [k for k, l in enumerate(lines) if l.startswith("v ")][3]
    lines[idx] = "v 0 inf 0"
    (small_db / "s000_a.obj").write_text("\n".join(lines) + "\n")
    build_fails(small_db, tmp_path, capsys, "s000_a.obj")


def test_missing_neutral(small_db, tmp_path, capsys):
    os.remove(small_db / "s002_neutral.obj")
    build_fails(small_db, tmp_path, capsys, "s002", "no neutral")


def test_one_subject(small_db, tmp_path, capsys):
    for p in small_db.iterdir():
        if not p.name.startswith("s000"):
            p.unlink()
    build_fails(small_db, tmp_path, capsys, "at least 2 subjects")


def test_unknown_expression_name(small_db, tmp_path, capsys):
    shutil.copy(small_db / "s000_a.obj", small_db / "s000_laugh.obj")
    build_fails(small_db, tmp_path, capsys, "s000_laugh.obj", "SUBJECT_EXPRESSION")


def test_empty_file(small_db, tmp_path, capsys):
    (small_db / "s001_e.obj").write_text("")
    build_fails(small_db, tmp_path, capsys, "s001_e.obj", "empty")


def test_manifest_duplicate_subject_and_unknown_expression(mesh_db_dir, tmp_path, capsys):
    with open(os.path.join(mesh_db_dir, "manifest.json")) as f:
        manifest = json.load(f)
    db = tmp_path / "db"
    db.mkdir()
    for entry in manifest["subjects"][:3]:
        os.symlink(os.path.join(mesh_db_dir, entry["id"]), db / entry["id"])
    duplicate = dict(manifest, subjects=manifest["subjects"][:3] + [manifest["subjects"][1]])
    (db / "manifest.json").write_text(json.dumps(duplicate))
    build_fails(db, tmp_path, capsys, "manifest.json", "'s001' appears twice")

    unknown = json.loads(json.dumps(manifest["subjects"][:3]))
    unknown[2]["files"]["grin"] = unknown[2]["files"]["a"]
    (db / "manifest.json").write_text(json.dumps(dict(manifest, subjects=unknown)))
    build_fails(db, tmp_path, capsys, "subject s002", "unknown expression 'grin'")


def test_subject_lacking_an_expression_is_skipped_and_said(small_db, tmp_path, capsys):
    os.remove(small_db / "s001_u.obj")
    out = tmp_path / "model.hyojo"
    assert cli.main(["build-model", "--db", str(small_db), "--out", str(out), "--quiet"]) == 0
    assert "subject s001 lacks u" in capsys.readouterr().err


def test_scan_template_is_named_only_by_a_raw_scan_manifest(scan_db_dir, mesh_db_dir, tmp_path):
    from hyojo.core.errors import HyojoError
    from hyojo.core.model.database import scan_template
    mesh, landmarks = scan_template(scan_db_dir)
    assert os.path.isfile(mesh) and os.path.isfile(landmarks) and landmarks.endswith(".json")
    assert scan_template(mesh_db_dir) == (None, None)  # in correspondence already: nothing to register with
    assert scan_template(tmp_path) == (None, None)
    (tmp_path / "manifest.json").write_text("{not json", encoding="utf-8")
    with pytest.raises(HyojoError, match="manifest.json: not a readable database manifest"):
        scan_template(tmp_path)
