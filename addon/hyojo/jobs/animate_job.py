"""bin/hyojo animate, inside headless Blender: face + model -> keys -> speech -> .blend, clip, sheet.

blender -b --factory-startup --python animate_job.py -- JOB.json; JOB.json holds the CLI's options.
Exit codes: 0 done, 2 an error (one line on stderr), 3 some script lines failed (the rest done).
"""
import json
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import hyojo  # noqa: E402
from hyojo import api  # noqa: E402
from hyojo.blender import mesh_arrays, render  # noqa: E402
from hyojo.core.model.database import read_landmarks_json  # noqa: E402
from hyojo.core.errors import HyojoError  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402


def say(text):
    sys.stderr.write("animate: %s\n" % text)
    sys.stderr.flush()


def load_face(job):
    mesh = read_mesh(job["face"])
    name = os.path.splitext(os.path.basename(job["face"]))[0]
    obj = bpy.data.objects.new(name, mesh_arrays.new_mesh(name, mesh.vertices, mesh.face_offsets, mesh.face_indices,
                                                         mesh.colors))
    bpy.context.scene.collection.objects.link(obj)
    # The database frame is Y-up (as OBJ files are); Blender is Z-up.
    obj.rotation_euler = (1.5707963267948966, 0.0, 0.0)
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


def run(job):
    bpy.ops.wm.read_homefile(use_empty=True)
    hyojo.register()
    scene = bpy.context.scene
    scene.render.fps = int(job.get("fps", 24))
    scene.hyojo.model_path = os.path.abspath(job["model"])
    model = api.load_model(job["model"])
    obj, landmarks = load_face(job)
    say("fitting %s to the model" % os.path.basename(job["face"]))
    use_landmarks = landmarks if len(obj.data.vertices) != model.vertex_count else None
    api.add_expression_shape_keys(obj, model, naming=job.get("naming", "hyojo"), landmarks=use_landmarks)
    start = int(job.get("start_frame", 1))
    results, failed = [], 0
    if job.get("text"):
        results.append(api.animate_text(obj, job["text"], start, rate=job.get("rate"), a=job.get("a"),
                                        smile=job.get("smile", 0.0), sound=job.get("wav")))
    elif job.get("voicevox"):
        results.append(api.animate_voicevox(obj, job["voicevox"], job.get("wav"), start, a=job.get("a")))
    elif job.get("lab"):
        results.append(api.animate_lab(obj, job["lab"], job.get("wav"), start, a=job.get("a")))
    elif job.get("script"):
        results = api.animate_script(obj, job["script"], start, a=job.get("a"))
        for r in results:
            if "error" in r:
                failed += 1
                say("line %d failed: %s" % (r["line"], r["error"]))
    ok = [r for r in results if "error" not in r]
    if not ok:
        raise HyojoError("nothing was animated")
    end = max(r["end_frame"] for r in ok) + 2
    scene.frame_start, scene.frame_end = start, end
    binding = api.binding_of(obj)
    lm_local = landmarks or template_landmarks_on(obj, model)
    render.setup(scene, obj, binding, lm_local, view=job.get("view", "front"), engine=job.get("engine", "EEVEE"),
                 resolution=tuple(job.get("resolution", (960, 720))), fps=scene.render.fps,
                 samples=int(job.get("samples", 16)))
    if job.get("out"):
        out = os.path.abspath(job["out"])
        tmp = os.path.join(os.path.dirname(out), ".tmp-" + os.path.basename(out))
        bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True)
        os.replace(tmp, out)
        say("wrote %s" % out)
    summary = {"frames": [start, end], "utterances": len(ok), "failed": failed,
               "morae": sum(len(r["mora_frames"]) for r in ok),
               "mora_frames": [f for r in ok for f, _ in r["mora_frames"]]}
    if job.get("contact_sheet"):
        frames, labels = [], []
        for r in ok:  # one tile per mora (per held expression)
            for frame, kana in r["mora_frames"]:
                frames.append(frame)
                labels.append("%s: %s" % (r["label"], kana))
        path, tiles, grid = render.contact_sheet(scene, frames, job["contact_sheet"], labels=labels)
        summary.update(contact_sheet=path, tiles=tiles, grid=list(grid))
        say("wrote %s (%d tiles)" % (path, tiles))
    if job.get("render"):
        say("rendering frames %d-%d" % (start, end))
        summary["render"] = render.render_movie(scene, job["render"], start, end)
        say("wrote %s" % summary["render"])
    if job.get("summary"):
        with open(job["summary"], "w") as f:
            json.dump(summary, f, indent=1)
    return 3 if failed else 0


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
