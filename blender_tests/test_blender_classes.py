"""hyojo.blender_classes through the installable zip, in fresh Blender sessions (separate processes
with their own user folders): a real window under Xvfb for the operators, undo and screenshots,
and everything unregistered on disable; and a zip without its native module, which must enable
with the error panel instead of a traceback. The sessions' scripts are in scenarios/."""
import json
import os
import shutil
import subprocess
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scenarios")

if "bpy" in sys.modules:
    pytest.skip("starts its own Blender processes; run from plain Python", allow_module_level=True)
if not shutil.which("blender") or not shutil.which("xvfb-run"):
    pytest.skip("needs blender and xvfb-run", allow_module_level=True)


def blender_env(tmp_path):
    env = dict(os.environ)
    env["BLENDER_USER_SCRIPTS"] = str(tmp_path / "user_scripts")
    env["BLENDER_USER_CONFIG"] = str(tmp_path / "user_config")
    return env


def package(tmp_path, *flags):
    if os.environ.get("HYOJO_SANITIZED") and "--without-native" not in flags:
        # The zip packs the portable Release module built for Blender's own Python (make addon); the
        # sanitized tree builds only the ASan one, which Blender, not built with ASan, cannot load.
        pytest.skip("packs the portable Release module, which the sanitized tree does not build")
    out = tmp_path / ("hyojo%s.zip" % "-".join(flags))
    subprocess.run([os.path.join(REPO, "bin", "package-addon"), str(out), *flags], check=True, capture_output=True)
    return str(out)


def test_zip_in_a_real_window(tmp_path, mesh_db_dir):
    report = tmp_path / "report.json"
    # A fresh user folder whose only setting is "no splash screen", so screenshots show the UI.
    subprocess.run(["blender", "-b", "--factory-startup", "--python-expr",
                    "import bpy; bpy.context.preferences.view.show_splash = False; bpy.ops.wm.save_userpref()"],
                   env=blender_env(tmp_path), capture_output=True, timeout=120)
    shots = os.environ.get("HYOJO_SCREENSHOTS", str(tmp_path))
    r = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1700x1500x24", "blender", "-p", "0", "0", "1600", "1400",
                        "--python", os.path.join(SCENARIOS, "scenario_ui_session.py"), "--", str(report),
                        package(tmp_path), mesh_db_dir, os.path.join(mesh_db_dir, "s011", "neutral.obj"), shots],
                       env=blender_env(tmp_path), capture_output=True, text=True, timeout=600)
    assert report.exists(), r.stdout[-3000:] + r.stderr[-3000:]
    result = json.loads(report.read_text())
    assert "error" not in result, result["error"]
    assert "HYOJO_PT_model" in result["panels"] and "HYOJO_OT_build_model" in result["panels"]
    assert result["package_file"].startswith(str(tmp_path)), "the zip's copy must be the one enabled"
    assert result["subjects"] == 12 and result["components"] >= 1 and result["accuracy"] > 0.8
    assert result["keys"] == ["Basis", "a", "i", "u", "e", "o", "smile_closed", "smile_open", "hyojo_blink"]
    assert result["keys_after_undo"] is None
    assert result["classes_left"] == [] and result["handlers_left"] == [] and not result["scene_settings_left"]
    assert os.path.getsize(os.path.join(shots, "addon_panels.png")) > 10000


def test_zip_without_native_module_shows_the_error_panel(tmp_path):
    report = tmp_path / "report.json"
    subprocess.run(["blender", "-b", "--factory-startup", "--python", os.path.join(SCENARIOS, "scenario_missing_native.py"),
                    "--", str(report), package(tmp_path, "--without-native")],
                   env=blender_env(tmp_path), capture_output=True, text=True, timeout=300)
    result = json.loads(report.read_text())
    assert "error" not in result, result.get("error")
    assert result["classes"] == ["HYOJO_PT_native_error"]
    assert "cpython-311" in result["message"] and "make" in result["message"]


def test_zip_with_a_damaged_face_pack_shows_the_error_panel(tmp_path):
    import zipfile
    good = package(tmp_path)
    damaged = tmp_path / "hyojo-damaged-pack.zip"
    with zipfile.ZipFile(good) as src, zipfile.ZipFile(damaged, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item)
            dst.writestr(item, data[: len(data) // 3] if item.filename == "hyojo/data/face_pack.npz" else data)
    report = tmp_path / "report.json"
    subprocess.run(["blender", "-b", "--factory-startup", "--python", os.path.join(SCENARIOS, "scenario_missing_native.py"),
                    "--", str(report), str(damaged)],
                   env=blender_env(tmp_path), capture_output=True, text=True, timeout=300)
    result = json.loads(report.read_text())
    assert "error" not in result, result.get("error")
    assert result["classes"] == ["HYOJO_PT_native_error"]
    assert "face_pack.npz: the face pack is damaged" in result["message"] and "make-face-pack" in result["message"]
