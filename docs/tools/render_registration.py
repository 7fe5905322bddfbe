"""Renders the registration figure for docs/registration.md from a scan database with ground truth
(`bin/hyojo sample-db --kind scan`, or make_face_db.py --kind scan):
the raw scan, the template fitted to it (colours sampled from the scan), the distance of every
fitted vertex to the ground truth without and with a shape prior, and the error of the
expression's motion from the neutral (what a model learns) when the scan is registered on its own,
when it is tracked from the subject's neutral, and when the template's blendshapes are fitted on
the neutral first.

    bin/hyojo sample-db --kind scan --out /tmp/scans --subjects 1
    blender -b --factory-startup --python docs/tools/render_registration.py -- \
        --db /tmp/scans --subject s000 --expression a --out docs/images/registration.png

The template, the shape prior (its first 30 identity modes) and the blendshapes are the face
pack's, as `bin/hyojo build-model` registers by default; --template, --shape-prior and
--blendshapes name others.
"""
import argparse
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "addon"))
from hyojo.blender import mesh_arrays  # noqa: E402
from hyojo.core.face_pack import DEFAULT_PATH as FACE_PACK  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.scan.pack_template import pack_template  # noqa: E402
from hyojo.core.scan.registration import read_landmarks, register_files, tracking_options  # noqa: E402
from hyojo.core.scan.shape_prior import read_blendshapes, read_shape_prior  # noqa: E402

FACE_END = 9409  # the ICT face region (vertices 0..9408); the rest is head, neck and mouth socket


def heat(mm, top=3.0):
    """0 mm blue -> top mm red (clipped)."""
    t = np.clip(mm / top, 0.0, 1.0)[:, None]
    cold, mid, hot = np.array([0.15, 0.3, 0.85]), np.array([0.95, 0.95, 0.9]), np.array([0.85, 0.1, 0.1])
    return np.where(t < 0.5, cold + (mid - cold) * (t / 0.5), mid + (hot - mid) * ((t - 0.5) / 0.5)).astype(np.float32)


def to_normalized(sim, points):
    return float(sim["s"]) * np.asarray(points, float) @ np.asarray(sim["R"]).T + np.asarray(sim["t"])


def add(name, vertices, offsets, indices, colors, offset_x):
    # Normalised frame: y up, z out of the face -> Blender: z up, -y towards the camera.
    v = np.empty((len(vertices), 3), np.float32)
    v[:, 0], v[:, 1], v[:, 2] = vertices[:, 0] + offset_x, -vertices[:, 2], vertices[:, 1]
    obj = bpy.data.objects.new(name, mesh_arrays.new_mesh(name, v, offsets, indices, colors))
    bpy.context.scene.collection.objects.link(obj)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    ap = argparse.ArgumentParser()
    ap.add_argument("--db", required=True)
    ap.add_argument("--subject", default="s000")
    ap.add_argument("--expression", default="a")
    ap.add_argument("--out", required=True)
    ap.add_argument("--template", help="a template OBJ with TEMPLATE.landmarks.json beside it (default: the face pack's)")
    ap.add_argument("--shape-prior", default=FACE_PACK)
    ap.add_argument("--shape-prior-modes", type=int, default=30)
    ap.add_argument("--blendshapes", default=FACE_PACK)
    args = ap.parse_args(argv)
    if args.template:
        template = read_mesh(args.template)
        template_landmarks = read_landmarks(os.path.splitext(args.template)[0] + ".landmarks.json")
    else:
        template, template_landmarks = pack_template()
    base = os.path.join(args.db, args.subject)
    scan_path = os.path.join(base, args.expression + ".obj")
    if not os.path.exists(scan_path):
        scan_path = scan_path[:-4] + ".ply"
    scan = read_mesh(scan_path)
    truth_of = lambda path: np.load(os.path.splitext(path)[0] + ".truth.npz", allow_pickle=False)
    neutral_path = scan_path.replace(os.sep + args.expression + ".", os.sep + "neutral.")
    truth, neutral_truth = truth_of(scan_path), truth_of(neutral_path)
    neutral = register_files(template, template_landmarks, neutral_path)
    alone = register_files(template, template_landmarks, scan_path)
    tracked = register_files(template, template_landmarks, scan_path, **tracking_options(neutral, scan_path))
    prior = read_shape_prior(args.shape_prior, template.vertex_count, template_landmarks[2], args.shape_prior_modes)
    neutral_prior = register_files(template, template_landmarks, neutral_path, shape_prior=prior)
    tracked_prior = register_files(template, template_landmarks, scan_path, **tracking_options(neutral_prior, scan_path))
    blendshapes = read_blendshapes(args.blendshapes, template.vertex_count, template_landmarks[2])
    rigged = register_files(template, template_landmarks, scan_path,
                            **tracking_options(neutral, scan_path, blendshapes))
    mm = 10.0 if tracked["report"]["scan_units"] == "cm" else 1.0

    bpy.ops.wm.read_factory_settings(use_empty=True)
    face = np.arange(FACE_END)
    # Only the face region's polygons, so the figure shows what the accuracy figures measure.
    fo, fi = template.face_offsets, template.face_indices
    keep = np.maximum.reduceat(fi, fo[:-1]) < FACE_END
    counts = np.diff(fo)[keep]
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
    indices = np.concatenate([fi[fo[f]:fo[f + 1]] for f in np.nonzero(keep)[0]]).astype(np.int32)
    def face_frame(points, t):  # undoes the simulated scan pose (file units -> mm)
        return (np.asarray(points, float) - t["t"]) @ t["R"] / float(t["scale"]) * 10.0

    true_motion = face_frame(truth["truth_vertices"], truth)[face] - face_frame(neutral_truth["truth_vertices"],
                                                                                 neutral_truth)[face]
    start = face_frame(neutral["vertices"], neutral_truth)[face]
    sim = alone["scan_to_normalized"]
    panels = [("scan", to_normalized(sim, scan.vertices), scan.face_offsets, scan.face_indices, scan.colors),
              ("fitted", tracked_prior["vertices_normalized"][face], offsets, indices, tracked_prior["colors"][face])]
    for label, result in (("tracked", tracked), ("tracked, shape prior", tracked_prior)):
        error = np.linalg.norm(result["vertices"][face] - truth["truth_vertices"][face], axis=1) * mm
        print("position error (%s): mean %.2f mm, p95 %.2f mm over the face region"
              % (label, error.mean(), np.percentile(error, 95)))
        panels.append(("position " + label, result["vertices_normalized"][face], offsets, indices, heat(error)))
    for label, result in (("alone", alone), ("tracked", tracked), ("blendshapes", rigged)):
        motion = face_frame(result["vertices"], truth)[face] - start
        e = np.linalg.norm(motion - true_motion, axis=1)
        print("motion error (%s): mean %.2f mm, p95 %.2f mm over the face region" % (label, e.mean(), np.percentile(e, 95)))
        panels.append(("motion " + label, result["vertices_normalized"][face], offsets, indices, heat(e)))
    for k, (label, v, fo_, fi_, colors) in enumerate(panels):
        add(label, v, fo_, fi_, colors, (k - (len(panels) - 1) / 2) * 24.0)

    scene = bpy.context.scene
    cam_data = bpy.data.cameras.new("camera")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = 24.0 * len(panels) + 4.0
    cam = bpy.data.objects.new("camera", cam_data)
    cam.location = (0, -200, -3)
    cam.rotation_euler = (math.pi / 2, 0, 0)
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "VERTEX"
    scene.render.resolution_x, scene.render.resolution_y = 300 * len(panels), 400
    scene.world = bpy.data.worlds.new("world")
    scene.render.filepath = os.path.abspath(args.out)
    bpy.ops.render.render(write_still=True)


main()
