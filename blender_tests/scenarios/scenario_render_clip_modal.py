"""Render Clip as the artist runs it, in a real window (under Xvfb): the modal operator starts the
background render, the panel's progress moves, and the panel's Cancel stops it, leaving no file
and the scene as it was (the finished render is tested without a window, in
blender_tests/jobs/test_render_job.py). Writes a JSON report for
blender_tests/editor/render/test_render_clip_modal.py.

blender -p 0 0 1024 768 --python scenario_render_clip_modal.py -- REPORT.json OUT_FOLDER"""
import json
import os
import sys
import time
import traceback

import bpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "addon"))
REPORT, OUT = sys.argv[sys.argv.index("--") + 1:][:2]
report = {"cancel_progress": []}
TIMEOUT_SECONDS = 150


def view3d():
    window = bpy.context.window_manager.windows[0]
    return dict(window=window, area=next(a for a in window.screen.areas if a.type == "VIEW_3D"))


def settings():
    r = bpy.context.scene.render
    return [bpy.context.scene.frame_start, bpy.context.scene.frame_end, r.resolution_x, r.resolution_y,
            bpy.context.scene.camera and bpy.context.scene.camera.name, len(bpy.data.objects)]


def start():
    import hyojo
    from hyojo.blender import mesh_arrays
    from hyojo.core.face_pack import load_face_pack
    hyojo.register()
    for default in list(bpy.data.objects):   # the start-up cube, camera and light: the clip is set up by Hyojo
        bpy.data.objects.remove(default)
    pack = load_face_pack()
    offsets, indices = pack.skin_faces()
    obj = bpy.data.objects.new("face", mesh_arrays.new_mesh("face", pack.vertices[:pack.skin_vertex_count], offsets,
                                                            indices))
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 400
    s = scene.hyojo_render
    s.engine, s.resolution_x, s.resolution_y, s.samples = "WORKBENCH", 64, 48, 1
    s.movie_path = os.path.join(OUT, "long.mp4")
    report["before"] = settings()
    with bpy.context.temp_override(**view3d()):
        report["invoke"] = sorted(bpy.ops.hyojo.render_clip("INVOKE_DEFAULT"))
    report["started"] = time.monotonic()
    bpy.app.timers.register(watch_cancel, first_interval=0.5)


def job():
    return bpy.context.window_manager.hyojo_render_job


def watch_cancel():
    try:
        if job().running and job().progress == 0 and time.monotonic() - report["started"] < TIMEOUT_SECONDS:
            return 0.5
        report["cancel_progress"].append(job().progress)
        with bpy.context.temp_override(**view3d()):
            report["cancel"] = sorted(bpy.ops.hyojo.cancel_render())
        bpy.app.timers.register(after_cancel, first_interval=2.0)
    except Exception:  # noqa: BLE001
        report["error"] = traceback.format_exc()
        finish()
    return None


def after_cancel():
    report["running_after_cancel"] = job().running
    report["files"] = sorted(os.listdir(OUT))
    report["after_cancel"] = settings()
    finish()
    return None


def finish():
    with open(REPORT, "w") as f:
        json.dump(report, f, indent=1)
    bpy.ops.wm.quit_blender()


def begin():
    try:
        start()
    except Exception:  # noqa: BLE001
        report["error"] = traceback.format_exc()
        finish()
    return None


bpy.app.timers.register(begin, first_interval=1.0)
