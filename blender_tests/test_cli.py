"""bin/hyojo end to end: build-model, info, generate (one mesh and frames), classify."""
import json
import os
import subprocess

import numpy as np

from hyojo.core.meshio import read_mesh

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HYOJO = os.path.join(REPO, "bin", "hyojo")


def run(*args):
    return subprocess.run([HYOJO, *args], capture_output=True, text=True)


def test_cli_round_trip(tmp_path, mesh_db_dir):
    model = tmp_path / "m.hyojo"
    r = run("build-model", "--db", mesh_db_dir, "--out", str(model), "--method", "linear")
    assert r.returncode == 0, r.stderr
    assert "build-model: 100%" in r.stderr and "wrote" in r.stderr

    info = json.loads(run("info", "--model", str(model)).stdout)
    assert info["method"] == "linear" and info["vertices"] == 13294 and len(info["subjects"]) == 12
    assert 0 < info["explained_variance"] <= 1 and info["components"] >= 1

    neutral = os.path.join(mesh_db_dir, "s003", "neutral.obj")
    out = tmp_path / "o.obj"
    frames = tmp_path / "frames"
    r = run("generate", "--model", str(model), "--face", neutral, "--expression", "o", "--strength", "1.5",
            "--out", str(out), "--frames", "6", "--out-dir", str(frames), "--easing", "linear")
    assert r.returncode == 0, r.stderr
    final = read_mesh(out)
    assert final.vertex_count == 13294 and final.face_count == 13226
    written = sorted(os.listdir(frames))
    assert len(written) == 7
    first, last = read_mesh(frames / written[0]), read_mesh(frames / written[-1])
    np.testing.assert_allclose(first.vertices, read_mesh(neutral).vertices, atol=1e-4)
    np.testing.assert_allclose(last.vertices, final.vertices, atol=1e-4)

    r = run("classify", "--model", str(model), "--neutral", neutral, "--face", str(out))
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout)
    assert result["expression"] == "o"
    assert abs(sum(result["probabilities"].values()) - 1) < 1e-6


def test_cli_errors_are_one_line(tmp_path):
    r = run("generate", "--model", str(tmp_path / "none.hyojo"), "--face", "x.obj", "--expression", "a",
            "--out", str(tmp_path / "o.obj"))
    assert r.returncode == 1  # a file it names is wrong: exit 1 (usage errors are 2)
    assert r.stderr.strip().count("\n") == 0 and "none.hyojo" in r.stderr
    assert not (tmp_path / "o.obj").exists()
