"""Registration speed: seconds per scan at ~100k and ~400k points (one midpoint subdivision of a
simulated range scan), and how the time grows; and one scan tracked from the subject's registered
neutral. Appends a section to docs/benchmarks.md with --write-docs."""
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import make_face_db, write_docs_section  # noqa: E402
from hyojo import native  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.registration import read_landmarks, register_files, tracking_options  # noqa: E402


def subdivide(v, f):
    """Each triangle into four through its edge midpoints (the surface is unchanged)."""
    e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(e, axis=0, return_inverse=True)
    mid = inverse.reshape(3, -1).T + len(v)
    v2 = np.vstack([v, (v[unique[:, 0]] + v[unique[:, 1]]) / 2])
    a, b, c = f.T
    ab, bc, ca = mid.T
    return v2, np.vstack([np.c_[a, ab, ca], np.c_[ab, b, bc], np.c_[ca, bc, c], np.c_[ab, bc, ca]])


def main():
    with tempfile.TemporaryDirectory() as tmp:
        make_face_db(tmp, 1, "--kind", "scan")
        template = read_mesh(os.path.join(tmp, "template.obj"))
        tnames, tpoints, tunits = read_landmarks(os.path.join(tmp, "template.landmarks.json"))
        scan = read_mesh(os.path.join(tmp, "s000", "smile_open.obj"))
        names, points, units = read_landmarks(os.path.join(tmp, "s000", "smile_open.landmarks.json"))
        template_landmarks = (tnames, tpoints, tunits)
        neutral = register_files(template, template_landmarks, os.path.join(tmp, "s000", "neutral.obj"))
        path = os.path.join(tmp, "s000", "smile_open.obj")
        t = time.perf_counter()
        register_files(template, template_landmarks, path, **tracking_options(neutral, path))
        tracked_seconds = time.perf_counter() - t
    v, f = scan.vertices.astype(np.float64), scan.face_indices.reshape(-1, 3)
    rows = []
    for level in range(2):
        if level:
            v, f = subdivide(v, f)
        offsets = np.arange(0, 3 * len(f) + 1, 3, dtype=np.int32)
        t = time.perf_counter()
        native.load().register_scan(template.vertices, template.face_offsets, template.face_indices, tnames, tpoints,
                                    v.astype(np.float32), offsets, f.astype(np.int32).ravel(), None, names, points,
                                    template_units=tunits, scan_units=units)
        rows.append((len(v), time.perf_counter() - t))
    (n1, t1), (n2, t2) = rows
    growth = np.log(t2 / t1) / np.log(n2 / n1)
    lines = ["| registration of one scan onto the %d-vertex template | %d points: %.2f s | %d points: %.2f s | "
             "%.2fx time for %.1fx points (exponent %.2f) |" % (template.vertex_count, n1, t1, n2, t2, t2 / t1, n2 / n1, growth),
             "| the same scan tracked from the subject's registered neutral (rigid alignment, surface warp, ICP; with reading the file) | "
             "%d points: %.2f s | - | %.2fx the independent registration |" % (n1, tracked_seconds, tracked_seconds / t1)]
    print("\n".join(lines))
    if "--write-docs" in sys.argv:
        write_docs_section("registration bench", ["| Hyojo | ~100k | ~400k | growth |", "|---|---:|---:|---:|"] + lines)


main()
