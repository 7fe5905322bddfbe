"""Registration accuracy against make_face_db.py's ground truth, and what it costs the model.

Makes a scan database and the mesh database of the same faces (same seed), registers every scan
on its own, tracked from the subject's neutral, tracked from a neutral registered with a shape
prior (the first --prior-modes of ICT-FaceKit's identity modes), and tracked from that neutral
fitting ICT-FaceKit's 53 expression blendshapes first, and measures over the face vertices the scan
covers: the position error of each registered vertex, and the error of each expression's motion
from the neutral. Then, leaving each subject out in turn, it builds models from the true meshes,
from the independently registered scans and from the tracked ones (each way), and compares their generation
error on the held-out subject (vs its true expressions). With --write-docs it replaces the
results section of docs/registration.md.

/usr/bin/python3 bench/bench_registration_accuracy.py [--subjects 12] [--prior-modes 30] [--write-docs]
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
from hyojo.core.model.database import Database, load_database  # noqa: E402
from hyojo.core.model.evaluation import face_region  # noqa: E402
from hyojo.core.expressions import LEARNT_EXPRESSIONS  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.model.model import build_model  # noqa: E402
from hyojo.core.scan.registration import in_start_frame, read_landmarks, register_files, tracking_options  # noqa: E402
from hyojo.core.scan.shape_prior import read_blendshapes, read_shape_prior  # noqa: E402

FACE_END = 9409       # the ICT face region (vertices 0..9408)
COVERED_MM = 2.0      # a true vertex counts when a scan point is this close: the scan saw it
# prior: tracked from a neutral fitted with the shape prior; blendshapes: the same, fitting the
# template's expression blendshapes before each tracked scan
MODES = ("independent", "tracked", "prior", "blendshapes")
ICT_MODEL = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), os.pardir, "shared", "corpus",
                         "ict_face_model.npz")


def face_frame(points, truth):
    """File coordinates -> the generator's face frame (undoes the simulated pose), in mm."""
    return (np.asarray(points, float) - truth["t"]) @ truth["R"] / float(truth["scale"]) * 10.0


def covered(scan, truth):
    from scipy.spatial import cKDTree  # noqa: PLC0415 (only the benchmark needs scipy)
    d = cKDTree(scan.vertices).query(truth["truth_vertices"][:FACE_END])[0] * 10.0
    return d <= COVERED_MM


def register_all(db, subjects, template, template_landmarks, prior, blendshapes):
    """Per-scan error rows and, per mode, the registered database stack in each neutral's frame."""
    rows, stacks = [], {m: {"neutrals": [], "expressions": [], "subject_of": [], "expression_of": []} for m in MODES}
    count, done = len(subjects) * (2 + len(MODES) * len(LEARNT_EXPRESSIONS)), 0

    def position_row(result, truth, cov, s, x, mode, seconds):
        e = np.linalg.norm(result["vertices"][:FACE_END] - truth["truth_vertices"][:FACE_END], axis=1)[cov] * 10.0
        return dict(subject=s, expression=x, mode=mode, mean=float(e.mean()), p95=float(np.percentile(e, 95)),
                    seconds=seconds)

    for i, s in enumerate(subjects):
        path = os.path.join(db, s, "neutral.obj")
        tn = np.load(path[:-4] + ".truth.npz", allow_pickle=False)
        cov_n = covered(read_mesh(path), tn)
        neutrals = {}
        for mode, kwargs in (("independent", {}), ("prior", {"shape_prior": prior})):
            t = time.perf_counter()
            neutrals[mode] = register_files(template, template_landmarks, path, **kwargs)
            rows.append(position_row(neutrals[mode], tn, cov_n, s, "neutral", mode, time.perf_counter() - t))
            done += 1
        neutrals["tracked"], neutrals["blendshapes"] = neutrals["independent"], neutrals["prior"]
        starts = {m: face_frame(n["vertices"], tn)[:FACE_END] for m, n in neutrals.items()}
        for mode in MODES:
            stacks[mode]["neutrals"].append(neutrals[mode]["vertices_normalized"])
        for k, x in enumerate(LEARNT_EXPRESSIONS):
            path = os.path.join(db, s, x + ".obj")
            truth = np.load(path[:-4] + ".truth.npz", allow_pickle=False)
            cov = covered(read_mesh(path), truth)
            true_motion = (face_frame(truth["truth_vertices"], truth)
                           - face_frame(tn["truth_vertices"], tn))[:FACE_END]
            for mode in MODES:
                t = time.perf_counter()
                options = {} if mode == "independent" else tracking_options(
                    neutrals[mode], path, blendshapes if mode == "blendshapes" else None)
                r = register_files(template, template_landmarks, path, **options)
                row = position_row(r, truth, cov, s, x, mode, time.perf_counter() - t)
                motion = face_frame(r["vertices"], truth)[:FACE_END] - starts[mode]
                m = np.linalg.norm(motion - true_motion, axis=1)[cov & cov_n]
                rows.append(dict(row, motion_mean=float(m.mean()), motion_p95=float(np.percentile(m, 95))))
                stack = stacks[mode]
                stack["expressions"].append(in_start_frame(r) if options else r["vertices_normalized"])
                stack["subject_of"].append(i)
                stack["expression_of"].append(k)
                done += 1
            sys.stderr.write("\rbench: registered %d/%d scans (%s %s)   " % (done, count, s, x))
            sys.stderr.flush()
    sys.stderr.write("\n")
    return rows, {m: Database("", list(subjects), np.stack(v["neutrals"]), np.stack(v["expressions"]),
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


def report_lines(rows, models, subjects, seconds, prior_modes):
    def by(x, mode, key):
        return np.mean([r[key] for r in rows if r["expression"] == x and r["mode"] == mode])
    lines = ["Measured by `make bench-registration-accuracy` (%d subjects x 8 scans of `make_face_db.py --kind "
             "scan`, seed 0: pose jitter, 0.2 mm depth noise, 1 mm landmark noise; %.0f min on 2 cores), over "
             "the face vertices each scan covers (a scan point within %.0f mm of the true vertex). *Position*: "
             "distance of each registered vertex to its true place. *Motion*: error of the expression's "
             "motion from the subject's neutral, which is what the model learns. *On its own*: the scan "
             "registered from the template; *tracked*: from the subject's registered neutral (the default); "
             "*prior*: tracked from a neutral registered with `--shape-prior` (the first %d of ICT-FaceKit's 100 "
             "identity modes; the scans are made from all 100, so the prior cannot fit them exactly); "
             "*blendshapes*: the same, fitting ICT-FaceKit's 53 expression blendshapes on the neutral before "
             "each tracked scan (`--blendshapes`; the scans' expressions are made from these same shapes, with "
             "jitter, asymmetry and leakage, so this column is the best case for a rig that matches the "
             "subjects' expressions)."
             % (subjects, seconds / 60, COVERED_MM, prior_modes), "",
             "| scan | position, on its own | position, tracked | position, prior | position, blendshapes "
             "| motion, on its own | motion, tracked | motion, prior | motion, blendshapes |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    cell = lambda x, mode, key="": "%.2f / %.2f mm" % (by(x, mode, key + "mean"), by(x, mode, key + "p95"))
    lines.append("| neutral | %s | %s | %s | %s | - | - | - | - |" % (
        cell("neutral", "independent"), cell("neutral", "independent"), cell("neutral", "prior"),
        cell("neutral", "prior")))
    for x in LEARNT_EXPRESSIONS:
        lines.append("| %s | %s |" % (x, " | ".join([cell(x, m) for m in MODES] + [cell(x, m, "motion_") for m in MODES])))
    lines += ["", "Each cell is mean / 95th percentile. Seconds per scan: %s." % ", ".join(
        "%s %.1f" % (m, np.mean([r["seconds"] for r in rows if r["mode"] == m])) for m in MODES), "",
        "Models built from these scans, each subject held out in turn (generation error on the held-out "
        "subject vs its true expressions, same vertices):", "",
        "| model built from | q = 0 | ratio | q = 1 | ratio |", "|---|---:|---:|---:|---:|"]
    for src, label in (("truth", "the true meshes"), ("independent", "scans registered on their own"),
                       ("tracked", "scans tracked from each neutral (the default)"),
                       ("prior", "scans tracked from each neutral, neutral fitted with the shape prior"),
                       ("blendshapes", "the same, fitting the expression blendshapes first")):
        lines.append("| %s | %.2f mm | %.2fx | %.2f mm | %.2fx |" % (
            label, models[src][0.0], models[src][0.0] / models["truth"][0.0], models[src][1.0],
            models[src][1.0] / models["truth"][1.0]))
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--subjects", type=int, default=12)
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument("--json", help="also write the per-scan rows and model errors here")
    ap.add_argument("--prior-modes", type=int, default=30, help="ICT identity modes in the shape prior (default 30)")
    args = ap.parse_args()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        scans = make_face_db(os.path.join(tmp, "scans"), args.subjects, "--kind", "scan")
        meshes = make_face_db(os.path.join(tmp, "meshes"), args.subjects)
        template = read_mesh(os.path.join(scans, "template.obj"))
        template_landmarks = read_landmarks(os.path.join(scans, "template.landmarks.json"))
        prior = read_shape_prior(ICT_MODEL, template.vertex_count, template_landmarks[2], args.prior_modes)
        blendshapes = read_blendshapes(ICT_MODEL, template.vertex_count, template_landmarks[2])
        mesh_db = load_database(meshes)
        subjects = list(mesh_db.subjects)
        rows, registered = register_all(scans, subjects, template, template_landmarks, prior, blendshapes)
        models = model_errors(mesh_db, scans, registered, face_region(mesh_db))
    lines = report_lines(rows, models, args.subjects, time.perf_counter() - t0, args.prior_modes)
    print("\n".join(lines))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"rows": rows, "models": models}, fh, indent=1)
    if args.write_docs:
        write_docs_section("registration accuracy", lines, doc="registration.md")


if __name__ == "__main__":
    main()
