"""Renders the README's expressions picture through the add-on itself: a face of the face pack
(e.g. `bin/hyojo sample-db`'s new face) gets the model's keys, its eyes and teeth and the render
preset, each expression is keyed on a frame of its own, and the contact sheet tiles them with
their names.

    bin/hyojo sample-db --out /tmp/db --subjects 8 --new-faces 1
    bin/hyojo build-model --db /tmp/db --out /tmp/model.hyojo
    blender -b --factory-startup --python docs/tools/render_expressions.py -- \
        --model /tmp/model.hyojo --face /tmp/db/new_faces/s008.obj --out docs/images/expressions.png
"""
import argparse
import math
import os
import sys

import bpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "addon"))
import hyojo  # noqa: E402
from hyojo import api  # noqa: E402
from hyojo.blender import mesh_arrays, render  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.naming import key_names  # noqa: E402

LABELS = {"a": "a (あ)", "i": "i (い)", "u": "u (う)", "e": "e (え)", "o": "o (お)",
          "smile_closed": "closed smile", "smile_open": "open smile"}


def face_object(path):
    mesh = read_mesh(path)
    obj = bpy.data.objects.new("face", mesh_arrays.new_mesh("face", mesh.vertices, mesh.face_offsets,
                                                           mesh.face_indices, mesh.colors))
    bpy.context.scene.collection.objects.link(obj)
    obj.rotation_euler = (math.pi / 2, 0.0, 0.0)  # the database is Y-up, Blender Z-up
    return obj


def key_one_expression_per_frame(obj, names):
    """Frame 1: the neutral; frame k + 2: expression k alone at 1."""
    blocks = obj.data.shape_keys.key_blocks
    for frame in range(1, len(names) + 2):
        for k, name in enumerate(names):
            blocks[name].value = 1.0 if frame == k + 2 else 0.0
            blocks[name].keyframe_insert("value", frame=frame)
    for curve in obj.data.shape_keys.animation_data.action.fcurves:
        for point in curve.keyframe_points:
            point.interpolation = "CONSTANT"


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", required=True)
    ap.add_argument("--face", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--resolution", default="400x400")
    ap.add_argument("--samples", type=int, default=16)
    args = ap.parse_args(argv)
    bpy.ops.wm.read_homefile(use_empty=True)
    hyojo.register()
    model = api.load_model(args.model)
    obj = face_object(args.face)
    api.add_expression_shape_keys(obj, model)
    expressions = [e for e in model.expressions if e in LABELS]
    names = [key_names("hyojo")[e] for e in expressions]
    key_one_expression_per_frame(obj, names)
    width, height = (int(x) for x in args.resolution.split("x"))
    scene = bpy.context.scene
    api.setup_render(scene, obj, resolution=(width, height), samples=args.samples)
    render.contact_sheet(scene, list(range(1, len(names) + 2)), os.path.abspath(args.out), columns=4,
                         labels=["neutral"] + [LABELS[e] for e in expressions])


main()
