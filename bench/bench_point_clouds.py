"""Point clouds against meshes: make_face_db.py's range scans registered as they are and with their
faces dropped (a binary PLY of the points and colours, as a scanner writes them), each subject's
neutral first and its expressions tracked from it. Measures, over the face vertices each scan
covers, the position error against the ground truth, the motion error from the neutral, and the
seconds per scan. With --write-docs it replaces the point-cloud section of docs/registration.md.

/usr/bin/python3 bench/bench_point_clouds.py [--subjects 2] [--write-docs]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import REPO, make_face_db, write_docs_section  # noqa: E402
from bench_registration_accuracy import FACE_END, covered, face_frame  # noqa: E402
from hyojo.core.expressions import LEARNT_EXPRESSIONS  # noqa: E402
from hyojo.core.meshio import read_mesh, write_mesh  # noqa: E402
from hyojo.core.scan.registration import read_landmarks, register_files, tracking_options  # noqa: E402


def drop_faces(db, subjects):
    """Each scan SCAN.obj also as SCAN_cloud.ply (points and colours only), landmarks beside it."""
    import shutil
    for s in subjects:
        for x in ("neutral",) + tuple(LEARNT_EXPRESSIONS):
            stem = os.path.join(db, s, x)
            scan = read_mesh(stem + ".obj")
            write_mesh(stem + "_cloud.ply", scan.vertices, colors=scan.colors)
            shutil.copyfile(stem + ".landmarks.json", stem + "_cloud.landmarks.json")


def register_subject(db, s, suffix, template, template_landmarks):
    """Per-scan (position mean mm, motion mean mm or None, seconds), neutral first, the rest tracked."""
    rows = []
    tn = np.load(os.path.join(db, s, "neutral.truth.npz"), allow_pickle=False)
    cov_n = covered(read_mesh(os.path.join(db, s, "neutral.obj")), tn)
    t = time.perf_counter()
    neutral = register_files(template, template_landmarks, os.path.join(db, s, "neutral" + suffix))
    seconds = time.perf_counter() - t
    e = np.linalg.norm(neutral["vertices"][:FACE_END] - tn["truth_vertices"][:FACE_END], axis=1)[cov_n] * 10.0
    rows.append((float(e.mean()), None, seconds))
    start = face_frame(neutral["vertices"], tn)[:FACE_END]
    for x in LEARNT_EXPRESSIONS:
        path = os.path.join(db, s, x + suffix)
        truth = np.load(os.path.join(db, s, x + ".truth.npz"), allow_pickle=False)
        cov = covered(read_mesh(os.path.join(db, s, x + ".obj")), truth)
        t = time.perf_counter()
        r = register_files(template, template_landmarks, path, **tracking_options(neutral, path))
        seconds = time.perf_counter() - t
        e = np.linalg.norm(r["vertices"][:FACE_END] - truth["truth_vertices"][:FACE_END], axis=1)[cov] * 10.0
        true_motion = (face_frame(truth["truth_vertices"], truth) - face_frame(tn["truth_vertices"], tn))[:FACE_END]
        m = np.linalg.norm(face_frame(r["vertices"], truth)[:FACE_END] - start - true_motion, axis=1)[cov & cov_n]
        rows.append((float(e.mean()), float(m.mean()), seconds))
    return rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--subjects", type=int, default=2)
    parser.add_argument("--write-docs", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as db:
        make_face_db(db, args.subjects, "--kind", "scan")
        subjects = sorted(d for d in os.listdir(db) if os.path.isdir(os.path.join(db, d)))
        drop_faces(db, subjects)
        template = read_mesh(os.path.join(db, "template.obj"))
        template_landmarks = read_landmarks(os.path.join(db, "template.landmarks.json"))
        points = np.mean([read_mesh(os.path.join(db, s, "neutral.obj")).vertex_count for s in subjects])
        results = {}
        for name, suffix in (("mesh", ".obj"), ("cloud", "_cloud.ply")):
            results[name] = [row for s in subjects for row in register_subject(db, s, suffix, template,
                                                                             template_landmarks)]
            sys.stderr.write("bench: registered the %d %s scans\n" % (len(results[name]), name))
    load = os.getloadavg()[0]
    commit = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()

    def means(name):
        rows = results[name]
        return (np.mean([r[0] for r in rows]), np.mean([r[1] for r in rows if r[1] is not None]),
                np.mean([r[2] for r in rows]))

    mesh, cloud = means("mesh"), means("cloud")
    lines = ["Measured by `make bench-point-clouds` (commit %s; %d subjects x 8 scans of `make_face_db.py --kind "
             "scan`, about %d points each; each subject's neutral registered from the database's template, its "
             "other scans tracked from it; 2 cores, load average %.1f during the run), over the face vertices "
             "each scan covers:" % (commit, len(subjects), points, load), "",
             "| scans given as | position error | motion error | seconds per scan |", "|---|---:|---:|---:|",
             "| meshes (the scanner's triangles) | %.2f mm | %.2f mm | %.2f s |" % mesh,
             "| point clouds (the same points, faces dropped) | %.2f mm | %.2f mm | %.2f s |" % cloud,
             "| ratio | %.2fx | %.2fx | %.2fx |" % tuple(c / m for c, m in zip(cloud, mesh))]
    print("\n".join(lines))
    if args.write_docs:
        write_docs_section("point cloud bench", lines, doc="registration.md")


if __name__ == "__main__":
    main()
