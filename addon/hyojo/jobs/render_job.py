"""Render Clip and Render Contact Sheet in their own headless Blender, on a saved copy of the artist's
scene, so their scene is never touched and Blender stays responsive; the add-on's operator watches
it (progress, Cancel).

blender -b --factory-startup COPY.blend --python render_job.py -- JOB.json
JOB.json: {"kind": "clip" or "sheet", "object": face name, "output": movie or PNG path, "frames":
[first, last] (a clip) or "tiles": [[frame, label], ...] (a sheet), "setup": keywords of
hyojo.api.setup_render, used only when the scene has no camera yet}. Prints progress lines
(core.background_job); exit 0 done, 2 an error (its line on stderr).
"""
import json
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import bpy  # noqa: E402

import hyojo  # noqa: E402
from hyojo import api  # noqa: E402
from hyojo.blender import render  # noqa: E402
from hyojo.core.background_job import progress_line  # noqa: E402
from hyojo.core.errors import HyojoError  # noqa: E402
from hyojo.core.progress import RenderProgress  # noqa: E402


def frame_lines():
    """A progress(done, total) printing a progress line per frame (with time a frame and left)."""
    state = {}

    def progress(done, total):
        if "counter" not in state or done == 0:
            state["counter"] = RenderProgress(total)
        counter = state["counter"]
        while counter.done < done:
            counter.frame_done()
        print(progress_line(done, total, counter.text()), flush=True)
    return progress


def run(job):
    hyojo.register()
    scene = bpy.context.scene
    obj = bpy.data.objects.get(job["object"])
    if obj is None:
        raise HyojoError("the copy of the scene has no object %r" % job["object"])
    bpy.context.view_layer.objects.active = obj
    if scene.camera is None and job.get("setup") is not None:
        api.setup_render(scene, obj, **job["setup"])
    if job.get("kind", "clip") == "sheet":
        tiles = job["tiles"]
        render.contact_sheet(scene, [frame for frame, _ in tiles], job["output"], labels=[t for _, t in tiles],
                             progress=frame_lines())
    else:
        render.render_movie(scene, job["output"], *job["frames"], progress=frame_lines(), atomic=False)


def main():
    with open(sys.argv[sys.argv.index("--") + 1], encoding="utf-8") as f:
        job = json.load(f)
    try:
        run(job)
        code = 0
    except HyojoError as error:
        sys.stderr.write("render: error: %s\n" % error)
        code = 2
    except Exception as error:  # noqa: BLE001
        sys.stderr.write(traceback.format_exc())
        sys.stderr.write("render: error: %s: %s\n" % (type(error).__name__, error))
        code = 2
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


main()
