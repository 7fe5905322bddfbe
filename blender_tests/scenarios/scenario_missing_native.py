"""Run by blender_tests/test_blender_classes.py: a zip without the native module (or with a
damaged face pack) still enables and registers the error panel only. Writes a JSON report.

blender -b --factory-startup --python THIS -- REPORT.json ZIP"""
import json
import sys
import traceback

import bpy

report_path, zip_path = sys.argv[sys.argv.index("--") + 1:]
report = {}
try:
    bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    bpy.ops.preferences.addon_enable(module="hyojo")
    report["classes"] = sorted(c for c in dir(bpy.types) if c.startswith("HYOJO_"))
    from hyojo.editor.native_error import HYOJO_PT_native_error
    report["message"] = HYOJO_PT_native_error.message
except Exception:  # noqa: BLE001
    report["error"] = traceback.format_exc()
with open(report_path, "w") as f:
    json.dump(report, f)
