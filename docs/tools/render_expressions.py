"""Renders a contact sheet of a model's expressions on one face, for the docs.

blender -b --factory-startup --python docs/tools/render_expressions.py -- \
    --model M.hyojo --face NEUTRAL.obj --out docs/images/expressions.png [--strength 1.0]
"""
import argparse
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "addon"))
from hyojo.blender import mesh_arrays  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.model.model import Model  # noqa: E402

NAMES = ["neutral", "a", "i", "u", "e", "o", "smile_closed", "smile_open"]


def add_face(name, vertices, mesh, offset_x, offset_z, colors=None):
    # Model frame: y up, z forward (out of the face) -> Blender: z up, -y forward.
    v = np.empty_like(vertices)
    v[:, 0], v[:, 1], v[:, 2] = vertices[:, 0] + offset_x, -vertices[:, 2], vertices[:, 1] + offset_z
    obj = bpy.data.objects.new(name, mesh_arrays.new_mesh(name, v, mesh.face_offsets, mesh.face_indices, colors))
    bpy.context.scene.collection.objects.link(obj)
    return obj


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", required=True)
    ap.add_argument("--face", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--strength", type=float, default=1.0)
    args = ap.parse_args(argv)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    model = Model.load(args.model)
    face = read_mesh(args.face)
    spacing, columns = 30.0, 4
    for k, name in enumerate(NAMES):
        vertices = face.vertices if name == "neutral" else model.generate(face.vertices, name, args.strength)
        add_face(name, vertices, face, (k % columns - 1.5) * spacing, -(k // columns - 0.5) * spacing * 1.25,
                 face.colors)
    scene = bpy.context.scene
    cam_data = bpy.data.cameras.new("camera")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = columns * spacing * 1.02
    cam = bpy.data.objects.new("camera", cam_data)
    cam.location = (0, -200, 0)
    cam.rotation_euler = (math.pi / 2, 0, 0)
    scene.collection.objects.link(cam)
    scene.camera = cam
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "VERTEX" if face.colors is not None else "SINGLE"
    scene.display.shading.single_color = (0.8, 0.62, 0.52)
    scene.render.resolution_x, scene.render.resolution_y = 1200, 760
    scene.render.film_transparent = False
    scene.world = bpy.data.worlds.new("world")
    scene.render.filepath = os.path.abspath(args.out)
    bpy.ops.render.render(write_still=True)


main()
