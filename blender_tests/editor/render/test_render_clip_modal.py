"""Render Clip in a real window (Xvfb): the modal operator's progress, the movie, and Cancel
(blender_tests/scenarios/scenario_render_clip_modal.py)."""
import json
import os
import shutil
import subprocess
import sys

import pytest

SCENARIO = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "scenarios",
                        "scenario_render_clip_modal.py")

if "bpy" in sys.modules:
    pytest.skip("starts its own Blender in a window; run from plain Python", allow_module_level=True)
if not shutil.which("blender") or not shutil.which("xvfb-run"):
    pytest.skip("needs blender and xvfb-run", allow_module_level=True)


def test_render_clip_shows_progress_and_cancels_in_a_window(tmp_path):
    env = dict(os.environ, BLENDER_USER_CONFIG=str(tmp_path / "config"), BLENDER_USER_SCRIPTS=str(tmp_path / "scripts"))
    out = tmp_path / "out"
    out.mkdir()
    report = tmp_path / "report.json"
    r = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1100x900x24", "blender", "--factory-startup", "-p", "0",
                        "0", "1024", "768", "--python", SCENARIO, "--", str(report), str(out)], env=env,
                       capture_output=True, text=True, timeout=400)
    assert report.exists(), r.stdout[-3000:] + r.stderr[-3000:]
    result = json.loads(report.read_text())
    assert "error" not in result, result["error"]
    assert result["invoke"] == ["RUNNING_MODAL"]
    assert result["cancel"] == ["FINISHED"] and 0 < result["cancel_progress"][0] < 1
    assert not result["running_after_cancel"] and result["files"] == []
    assert result["after_cancel"] == result["before"]
