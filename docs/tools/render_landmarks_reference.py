"""Draws addon/hyojo/data/landmarks_reference.png, the Landmarks panel's reference picture: the face
pack's generic face from the front, shaded, with the 14 landmarks numbered as the panel lists them.

    /usr/bin/python3 docs/tools/render_landmarks_reference.py
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "addon"))
from hyojo.core.face_pack import load_face_pack  # noqa: E402
from hyojo.core.fit.landmark_names import PLACED_LANDMARKS  # noqa: E402

OUT = os.path.join(REPO, "addon", "hyojo", "data", "landmarks_reference.png")
PIXELS = (256, 300)
LIGHT = np.array([0.3, 0.4, 1.0]) / np.linalg.norm([0.3, 0.4, 1.0])


def main():
    pack = load_face_pack()
    v = pack.vertices[:pack.regions["head_and_neck"][1]].astype(float)
    offsets, indices = pack.skin_faces()
    quads = [indices[offsets[k]:offsets[k + 1]] for k in range(len(offsets) - 1)]
    quads = [q for q in quads if q.max() < len(v)]
    corners = [v[q] for q in quads]
    normals = np.array([np.cross(c[1] - c[0], c[2] - c[0]) for c in corners])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True) + 1e-12
    front = normals[:, 2] > 0
    depth = np.array([c[:, 2].mean() for c in corners])
    order = [k for k in np.argsort(depth) if front[k]]
    shade = np.clip(normals[order] @ LIGHT, 0, 1) * 0.75 + 0.2
    fig = plt.figure(figsize=(PIXELS[0] / 100, PIXELS[1] / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    colours = plt.cm.gray(shade) * [1, 0.93, 0.86, 1]
    ax.add_collection(PolyCollection([corners[k][:, :2] for k in order], facecolors=colours, edgecolors=colours,
                                     linewidths=0.4))
    points = pack.landmarks(pack.vertices)
    for number, name in enumerate(PLACED_LANDMARKS, 1):
        x, y, _ = points[name]
        ax.plot(x, y, "o", ms=9, mfc="#ffcc33", mec="black", mew=0.8)
        ax.text(x, y, str(number), ha="center", va="center", fontsize=6, weight="bold")
    ax.set_xlim(-9, 9)
    ax.set_ylim(-10.5, 10.5)
    ax.set_aspect("equal")
    ax.axis("off")
    fig.savefig(OUT, facecolor="#303030")
    print(OUT)


if __name__ == "__main__":
    main()
