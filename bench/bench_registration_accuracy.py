"""Registration accuracy against make_face_db.py's ground truth, and what it costs the model.

Makes a scan database and the mesh database of the same faces (same seed), registers every scan
on its own and tracked from the subject's neutral, and measures over the face vertices the scan
covers: the position error of each registered vertex, and the error of each expression's motion
from the neutral. Then, leaving each subject out in turn, it builds models from the true meshes,
from the independently registered scans and from the tracked ones, and compares their generation
error on the held-out subject (vs its true expressions). With --write-docs it replaces the
results section of docs/registration.md.

/usr/bin/python3 bench/bench_registration_accuracy.py [--subjects 12] [--write-docs]
"""
import argparse
import json
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import make_face_db, write_docs_section  # noqa: E402
from hyojo import native  # noqa: E402
from hyojo.core.database import Database, load_database  # noqa: E402
from hyojo.core.evaluation import face_region  # noqa: E402
from hyojo.core.expressions import LEARNT_EXPRESSIONS  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.model import build_model  # noqa: E402
from hyojo.core.registration import in_start_frame, read_landmarks, register_files, tracking_options  # noqa: E402

FACE_END = 9409       # the ICT face region (vertices 0..9408)
COVERED_MM = 2.0      # a true vertex counts when a scan point is this close: the scan saw it
MODES = ("independent", "tracked")


def face_frame(points, truth):
    """File coordinates -> the generator's face frame (undoes the simulated pose), in mm."""
    return (np.asarray(points, float) - truth["t"]) @ truth["R"] / float(truth["scale"]) * 10.0


def covered(scan, truth):
    from scipy.spatial import cKDTree  # noqa: PLC0415 (only the benchmark needs scipy)
    d = cKDTree(scan.vertices).query(truth["truth_vertices"][:FACE_END])[0] * 10.0
    return d <= COVERED_MM


def register_all(db, subjects, template, template_landmarks):
    """Per-scan error rows and, per mode, the registered database stack in each neutral's frame."""
    rows, stacks = [], {m: {"expressions": [], "subject_of": [], "expression_of": []} for m in MODES}
    neutrals = []
    count, done = len(subjects) * (1 + 2 * len(LEARNT_EXPRESSIONS)), 0
    for i, s in enumerate(subjects):
        path = os.path.join(db, s, "neutral.obj")
        tn = np.load(path[:-4] + ".truth.npz", allow_pickle=False)
        cov_n = covered(read_mesh(path), tn)
        t = time.perf_counter()
        neutral = register_files(template, template_landmarks, path)
        e = np.linalg.norm(neutral["vertices"][:FACE_END] - tn["truth_vertices"][:FACE_END], axis=1)[cov_n] * 10.0
        rows.append(dict(subject=s, expression="neutral", mode="independent", mean=float(e.mean()),
                         p95=float(np.percentile(e, 95)), seconds=time.perf_counter() - t))
        neutrals.append(neutral["vertices_normalized"])
        start = face_frame(neutral["vertices"], tn)[:FACE_END]
        done += 1
        for k, x in enumerate(LEARNT_EXPRESSIONS):
            path = os.path.join(db, s, x + ".obj")
            truth = np.load(path[:-4] + ".truth.npz", allow_pickle=False)
            cov = covered(read_mesh(path), truth)
            true_motion = (face_frame(truth["truth_vertices"], truth)
                           - face_frame(tn["truth_vertices"], tn))[:FACE_END]
            for mode in MODES:
                t = time.perf_counter()
                options = tracking_options(neutral, path) if mode == "tracked" else {}
                r = register_files(template, template_landmarks, path, **options)
                seconds = time.perf_counter() - t
                e = np.linalg.norm(r["vertices"][:FACE_END] - truth["truth_vertices"][:FACE_END], axis=1)[cov] * 10.0
                motion = face_frame(r["vertices"], truth)[:FACE_END] - start
                m = np.linalg.norm(motion - true_motion, axis=1)[cov & cov_n]
                rows.append(dict(subject=s, expression=x, mode=mode, mean=float(e.mean()),
                                 p95=float(np.percentile(e, 95)), motion_mean=float(m.mean()),
                                 motion_p95=float(np.percentile(m, 95)), seconds=seconds))
                stack = stacks[mode]
                stack["expressions"].append(in_start_frame(r) if options else r["vertices_normalized"])
                stack["subject_of"].append(i)
                stack["expression_of"].append(k)
                done += 1
            sys.stderr.write("\rbench: registered %d/%d scans (%s %s)   " % (done, count, s, x))
            sys.stderr.flush()
    sys.stderr.write("\n")
    return rows, {m: Database("", list(subjects), np.stack(neutrals), np.stack(v["expressions"]),
                              np.array(v["subject_of"], np.int32), np.array(v["expression_of"], np.int32),
                              template, None, "cm") for m, v in stacks.items()}


def model_errors(mesh_db, scan_db, registered, region):
    """Leave-one-subject-out generation error (mm, mean over covered face-region vertices) per
    source of training data ("truth", and each registration mode) and strength q."""
    out = {src: {q: [] for q in (0.0, 1.0)} for src in ("truth",) + MODES}
    normalization = native.load().normalization_transform
    for s in mesh_db.subjects:
        models = {"truth": build_model(mesh_db.without([s]))}
        for mode in MODES:
            models[mode] = build_model(registered[mode].without([s]))
        names, points, _ = read_landmarks(os.path.join(mesh_db.root, s, "neutral.landmarks.json"))
        rotation = np.asarray(normalization(names, points)["R"])  # face frame -> the paper's frame
        neutral = mesh_db.expression_mesh(s, "neutral")
        tn = np.load(os.path.join(scan_db, s, "neutral.truth.npz"), allow_pickle=False)
        cov_n = covered(read_mesh(os.path.join(scan_db, s, "neutral.obj")), tn)
        for x in LEARNT_EXPRESSIONS:
            truth = np.load(os.path.join(scan_db, s, x + ".truth.npz"), allow_pickle=False)
            seen = np.zeros(mesh_db.vertex_count, bool)
            seen[:FACE_END] = covered(read_mesh(os.path.join(scan_db, s, x + ".obj")), truth) & cov_n
            sel = np.intersect1d(region, np.nonzero(seen)[0])
            true = mesh_db.expression_mesh(s, x) - neutral
            for src, model in models.items():
                reference = true if src == "truth" else true @ rotation.T
                for q in (0.0, 1.0):
                    d = model.displacement(x, q)
                    out[src][q].append(float(np.linalg.norm(d[sel] - reference[sel], axis=1).mean() * 10.0))
    return {src: {q: float(np.mean(v)) for q, v in qs.items()} for src, qs in out.items()}


def report_lines(rows, models, subjects, seconds):
    by = lambda x, mode, key: np.mean([r[key] for r in rows if r["expression"] == x and r["mode"] == mode])
    lines = ["Measured by `make bench-registration-accuracy` (%d subjects x 8 scans of `make_face_db.py --kind "
             "scan`, seed 0: pose jitter, 0.2 mm depth noise, 1 mm landmark noise; %.0f min on 2 cores), over "
             "the face vertices each scan covers (a scan point within %.0f mm of the true vertex). *Position*: "
             "distance of each registered vertex to its true place. *Motion*: error of the expression's "
             "motion from the subject's neutral, which is what the model learns." % (subjects, seconds / 60, COVERED_MM),
             "",
             "| scan | position, on its own: mean / p95 | position, tracked: mean / p95 | motion, on its own: mean / p95 "
             "| motion, tracked: mean / p95 |", "|---|---:|---:|---:|---:|"]
    n = [r for r in rows if r["expression"] == "neutral"]
    lines.append("| neutral | %.2f / %.2f mm | - | - | - |" % (np.mean([r["mean"] for r in n]), np.mean([r["p95"] for r in n])))
    for x in LEARNT_EXPRESSIONS:
        lines.append("| %s | %.2f / %.2f mm | %.2f / %.2f mm | %.2f / %.2f mm | %.2f / %.2f mm |" % (
            x, by(x, "independent", "mean"), by(x, "independent", "p95"), by(x, "tracked", "mean"),
            by(x, "tracked", "p95"), by(x, "independent", "motion_mean"), by(x, "independent", "motion_p95"),
            by(x, "tracked", "motion_mean"), by(x, "tracked", "motion_p95")))
    t = [r["seconds"] for r in rows]
    lines += ["", "Seconds per scan: %.1f (independent %.1f, tracked %.1f)." % (
        np.mean(t), np.mean([r["seconds"] for r in rows if r["mode"] == "independent"]),
        np.mean([r["seconds"] for r in rows if r["mode"] == "tracked"])), "",
        "Models built from these scans, each subject held out in turn (generation error on the held-out "
        "subject vs its true expressions, same vertices):", "",
        "| model built from | q = 0 | ratio | q = 1 | ratio |", "|---|---:|---:|---:|---:|"]
    for src, label in (("truth", "the true meshes"), ("independent", "scans registered on their own"),
                       ("tracked", "scans tracked from each neutral (the default)")):
        lines.append("| %s | %.2f mm | %.2fx | %.2f mm | %.2fx |" % (
            label, models[src][0.0], models[src][0.0] / models["truth"][0.0], models[src][1.0],
            models[src][1.0] / models["truth"][1.0]))
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--subjects", type=int, default=12)
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument("--json", help="also write the per-scan rows and model errors here")
    args = ap.parse_args()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        scans = make_face_db(os.path.join(tmp, "scans"), args.subjects, "--kind", "scan")
        meshes = make_face_db(os.path.join(tmp, "meshes"), args.subjects)
        template = read_mesh(os.path.join(scans, "template.obj"))
        template_landmarks = read_landmarks(os.path.join(scans, "template.landmarks.json"))
        mesh_db = load_database(meshes)
        subjects = list(mesh_db.subjects)
        rows, registered = register_all(scans, subjects, template, template_landmarks)
        models = model_errors(mesh_db, scans, registered, face_region(mesh_db))
    lines = report_lines(rows, models, args.subjects, time.perf_counter() - t0)
    print("\n".join(lines))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"rows": rows, "models": models}, fh, indent=1)
    if args.write_docs:
        write_docs_section("registration accuracy", lines, doc="registration.md")


main()
