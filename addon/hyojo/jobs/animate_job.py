"""bin/hyojo animate, inside headless Blender: face + model -> keys -> speech -> .blend, clip, sheet.

blender -b --factory-startup --python animate_job.py -- JOB.json; JOB.json holds the CLI's options.
Exit codes: 0 done, 2 an error (one line on stderr), 3 some script lines failed (the rest done).
"""
import json
import math
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import hyojo  # noqa: E402
from hyojo import api  # noqa: E402
from hyojo.blender import mesh_arrays, render  # noqa: E402
from hyojo.core.atomic import replacing, write_text_atomically  # noqa: E402
from hyojo.core.model.database import read_landmarks_json  # noqa: E402
from hyojo.core.errors import HyojoError  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.progress import RenderProgress  # noqa: E402


def say(text):
    sys.stderr.write("animate: %s\n" % text)
    sys.stderr.flush()


def load_face(job):
    mesh = read_mesh(job["face"])
    name = os.path.splitext(os.path.basename(job["face"]))[0]
    obj = bpy.data.objects.new(name, mesh_arrays.new_mesh(name, mesh.vertices, mesh.face_offsets, mesh.face_indices,
                                                         mesh.colors))
    bpy.context.scene.collection.objects.link(obj)
    # The database frame is Y-up (as OBJ files are); Blender is Z-up: a quarter turn about x.
    obj.rotation_euler = (math.pi / 2, 0.0, 0.0)
    bpy.context.view_layer.objects.active = obj
    landmarks = read_landmarks_json(job["landmarks"])[0] if job.get("landmarks") else None
    return obj, landmarks


def template_landmarks_on(obj, model):
    """The model's template landmarks carried onto a face of the template's topology."""
    from hyojo.blender.shape_keys import basis_positions
    from hyojo.core.fit.face_fit import similarity_fit
    if not model.landmarks or len(obj.data.vertices) != model.vertex_count:
        return None
    s, r, t = similarity_fit(model.template_vertices, basis_positions(obj))
    return {n: (s * r @ np.array(p) + t).tolist() for n, p in model.landmarks.items()}


# The clip goes on this many frames past the last utterance, so it ends on the mouth at rest.
REST_FRAMES = 2


def run(job):
    """The whole job as named stages; returns the exit code (3 when some script lines failed)."""
    bpy.ops.wm.read_homefile(use_empty=True)
    hyojo.register()
    scene = bpy.context.scene
    scene.render.fps = int(job.get("fps", 24))
    scene.hyojo.model_path = os.path.abspath(job["model"])  # the saved .blend reloads it when opened
    model = api.load_model(job["model"])
    obj, landmarks = load_face(job)
    say("fitting %s to the model" % os.path.basename(job["face"]))
    use_landmarks = landmarks if len(obj.data.vertices) != model.vertex_count else None
    api.add_expression_shape_keys(obj, model, naming=job.get("naming", "hyojo"), landmarks=use_landmarks)
    start = int(job.get("start_frame", 1))
    ok, failed = animate(obj, job, start)
    end = max(r["end_frame"] for r in ok) + REST_FRAMES
    scene.frame_start, scene.frame_end = start, end
    api.setup_render(scene, obj, landmarks or template_landmarks_on(obj, model), view=job.get("view", "front"),
                     engine=job.get("engine", "EEVEE"), resolution=tuple(job.get("resolution", (960, 720))),
                     fps=scene.render.fps, samples=int(job.get("samples", 16)), captions=bool(job.get("captions")))
    why = api.parts_missing_reason(obj)
    say(why if why else "eyes, teeth, gums and tongue from the face pack, following the jaw")
    write_outputs(scene, obj, job, ok, failed, start, end)
    return 3 if failed else 0


def animate(obj, job, start):
    """Keys the job's speech source; returns (the results that worked, how many script lines failed)."""
    options = dict(a=job.get("a"), naming=job.get("naming", "hyojo"), blinks=not job.get("no_blinks"))
    results = []
    voice = job.get("voice_settings") if job.get("voice") == "espeak" else None
    if job.get("text") and job.get("audio"):
        say("aligning %s to the text" % os.path.basename(job["audio"]))
        results.append(api.animate_recording(obj, job["audio"], job["text"], start, smile=job.get("smile", 0.0),
                                             min_confidence=job.get("min_confidence"), **options))
        say("aligned with confidence %.2f" % results[-1]["alignment"]["confidence"])
    elif job.get("text") and voice:
        results.append(api.animate_espeak(obj, job["text"], job["wav"], start, rate=voice["rate"], pitch=voice["pitch"],
                                          voice=voice["voice"], smile=job.get("smile", 0.0), **options))
        say("wrote %s" % job["wav"])
    elif job.get("text"):
        results.append(api.animate_text(obj, job["text"], start, rate=job.get("rate"), smile=job.get("smile", 0.0),
                                        sound=job.get("wav"), **options))
    elif job.get("voicevox"):
        results.append(api.animate_voicevox(obj, job["voicevox"], job.get("wav"), start, **options))
    elif job.get("lab"):
        results.append(api.animate_lab(obj, job["lab"], job.get("wav"), start, **options))
    elif job.get("script"):
        results = api.animate_script(obj, job["script"], start, voice_dir=job.get("voice_dir") if voice else None,
                                     voice=voice, **options)
    for r in results:
        if "error" in r:
            say("line %d failed: %s" % (r["line"], r["error"]))
    ok = [r for r in results if "error" not in r]
    if not ok:
        raise HyojoError("nothing was animated")
    return ok, len(results) - len(ok)


def progress_lines(what):
    """A progress(done, total) that says a line per frame or per few seconds: done, seconds a
    frame, time left."""
    state = {}

    def progress(done, total):
        counter = state.get("counter")
        if counter is None or done == 0:  # a render starts: its clock starts
            counter = state["counter"] = RenderProgress(total)
        line = None
        while counter.done < done:
            line = counter.frame_done() or line
        if line:
            say("%s: %s" % (what, line))
    return progress


def write_outputs(scene, obj, job, ok, failed, start, end):
    """The .blend, contact sheet, movie and JSON summary the job asks for."""
    if job.get("out"):
        out = os.path.abspath(job["out"])
        with replacing(out) as tmp:
            bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True)
        say("wrote %s" % out)
    summary = {"frames": [start, end], "utterances": len(ok), "failed": failed,
               "morae": sum(len(r["mora_frames"]) for r in ok),
               "mora_frames": [f for r in ok for f, _ in r["mora_frames"]]}
    if any("alignment" in r for r in ok):
        summary["alignment"] = [r["alignment"] for r in ok if "alignment" in r]
    if any("wav" in r for r in ok):
        summary["wav"] = [r["wav"] for r in ok if "wav" in r]
    if job.get("contact_sheet"):
        # One tile per mora (per held expression), labelled with its utterance.
        tiles = [(frame, "%s: %s" % (r["label"], kana)) for r in ok for frame, kana in r["mora_frames"]]
        path, count, grid = render.contact_sheet(scene, [f for f, _ in tiles], job["contact_sheet"],
                                                 labels=[label for _, label in tiles],
                                                 progress=progress_lines("contact sheet"))
        summary.update(contact_sheet=path, tiles=count, grid=list(grid))
        say("wrote %s (%d tiles)" % (path, count))
    if job.get("export"):
        summary["export"] = api.export_gltf(scene, obj, job["export"], (start, end))
        say("wrote %s" % job["export"])
    if job.get("render"):
        say("rendering frames %d-%d" % (start, end))
        summary["render"] = render.render_movie(scene, job["render"], start, end, progress=progress_lines("clip"))
        say("wrote %s" % summary["render"])
    if job.get("summary"):
        write_text_atomically(job["summary"], json.dumps(summary, indent=1))


def main():
    with open(sys.argv[sys.argv.index("--") + 1]) as f:
        job = json.load(f)
    try:
        code = run(job)
    except HyojoError as error:
        say("error: %s" % error)
        code = 2
    except Exception:  # noqa: BLE001
        sys.stderr.write(traceback.format_exc())
        code = 2
    sys.stdout.flush()
    os._exit(code)  # leave Blender at once with this code


main()
