"""make bench: Hyojo's native core against numpy/LAPACK on the same data, printed as ratios.

Model PCA vs numpy.linalg.svd and vs the Gram product alone, on the displacements of a
40-subject database from ../shared's ICT corpus (40 x 7 expressions x 13,294 vertices), and
generating one expression vs a plain memory copy of its output. With --write-docs the table is
also written to docs/benchmarks.md.
"""
import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import REPO, best_of, make_face_db, write_docs_section  # noqa: E402

from hyojo import native  # noqa: E402
from hyojo.core.model.database import load_database  # noqa: E402
from hyojo.core.model.model import build_model  # noqa: E402


def machine_line():
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    try:
        commit = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True).stdout.strip()
    except OSError:
        commit = "?"
    blas = "numpy %s" % np.__version__
    return "%d cores, %s; %s; commit %s" % (os.cpu_count(), cpu, blas, commit or "?")


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--subjects", type=int, default=40)
    ap.add_argument("--write-docs", action="store_true", help="also write docs/benchmarks.md")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        sys.stderr.write("bench: making a %d-subject database...\n" % args.subjects)
        make_face_db(tmp, args.subjects)
        db = load_database(tmp)
        load_seconds = best_of(lambda: load_database(tmp), 3)
        mesh_files = [os.path.join(d, f) for d, _, names in os.walk(tmp) for f in names if f.endswith(".obj")]
        read_seconds = best_of(lambda: [open(f, "rb").read() for f in mesh_files], 3)  # the bytes alone

    n, v = len(db.expressions), db.vertex_count
    x = (db.expressions - db.neutrals[db.subject_of]).reshape(n, 3 * v).astype(np.float32)
    sys.stderr.write("bench: displacement matrix %d x %d\n" % x.shape)
    rows = []

    # --- PCA ---
    centered = x - x.mean(axis=0)
    # In turn, so both see the same load on a shared machine; the best of each.
    hyojo_pca, gram = float("inf"), float("inf")
    for _ in range(8):
        hyojo_pca = min(hyojo_pca, best_of(lambda: native.load().fit_pca(x, 0, 0.98), 1))
        gram = min(gram, best_of(lambda: centered @ centered.T, 1))
    svd = best_of(lambda: np.linalg.svd(x - x.mean(axis=0), full_matrices=False), 2)
    ours = native.load().fit_pca(x, 0, 1.0)
    u, s, vt = np.linalg.svd(centered.astype(np.float64), full_matrices=False)
    k = min(10, len(ours["variances"]))
    agree = float(np.max(np.abs(ours["variances"][:k] - s[:k] ** 2 / (n - 1)) / (s[:k] ** 2 / (n - 1))))
    rows.append(("model PCA (snapshot, float32)", hyojo_pca, "numpy.linalg.svd of the same matrix", svd))
    rows.append(("model PCA (snapshot, float32)", hyojo_pca, "numpy Gram product Xc Xc^T alone", gram))

    # --- generation ---
    model = build_model(db, method="rbf")
    neutral = db.neutrals[0]
    out = np.empty_like(neutral)
    generate = best_of(lambda: model.generate(neutral, "a", 1.0), 200)
    copy = best_of(lambda: np.copyto(out, neutral), 200)
    rows.append(("generate one expression (rbf, K=%d)" % model._m.components, generate,
                 "np.copyto of its (V, 3) output", copy))
    linear = build_model(db, method="linear")
    generate_linear = best_of(lambda: linear.generate(neutral, "a", 1.0), 200)
    rows.append(("generate one expression (linear)", generate_linear, "np.copyto of its (V, 3) output", copy))

    t = time.perf_counter()
    build_model(db, method="rbf")
    build_seconds = time.perf_counter() - t

    lines = ["| Hyojo | time | reference | time | ratio |", "|---|---:|---|---:|---:|"]
    for name, ours_t, ref, ref_t in rows:
        lines.append("| %s | %.2f ms | %s | %.2f ms | %.2fx |" % (name, 1e3 * ours_t, ref, 1e3 * ref_t, ours_t / ref_t))
    table = "\n".join(lines)
    extra = ("Matrix: %d x %d (%d subjects x 7 expressions x %d vertices x 3). PCA variances agree with a "
             "float64 SVD to %.1e (relative, first %d components). Whole model build (PCA, 7 RBF transfer "
             "vectors with cross-validation, classifier): %.2f s; loading the %d OBJ files: %.2f s (%.1fx reading "
             "their bytes alone, %.2f s; two threads). Load average while measuring: %s."
             % (n, 3 * v, len(db.subjects), v, agree, k, build_seconds, n + len(db.subjects), load_seconds,
                load_seconds / read_seconds, read_seconds, open("/proc/loadavg").read().split()[0]))
    print("machine: " + machine_line())
    print(table)
    print(extra)
    if args.write_docs:
        write_docs_section("model bench", ["Machine: " + machine_line(), "", table, "", extra])


if __name__ == "__main__":
    main()
