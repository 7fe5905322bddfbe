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
from bench_common import REPO, best_of, make_face_db  # noqa: E402

from hyojo import native  # noqa: E402
from hyojo.core.database import load_database  # noqa: E402
from hyojo.core.model import build_model  # noqa: E402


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
        t = time.perf_counter()
        db = load_database(tmp)
        load_seconds = time.perf_counter() - t

    n, v = len(db.expressions), db.vertex_count
    x = (db.expressions - db.neutrals[db.subject_of]).reshape(n, 3 * v).astype(np.float32)
    sys.stderr.write("bench: displacement matrix %d x %d\n" % x.shape)
    rows = []

    # --- PCA ---
    hyojo_pca = best_of(lambda: native.load().fit_pca(x, 0, 0.98), 5)
    centered = x - x.mean(axis=0)
    gram = best_of(lambda: centered @ centered.T, 5)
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
             "vectors with cross-validation, classifier): %.2f s; loading the %d OBJ files: %.2f s."
             % (n, 3 * v, len(db.subjects), v, agree, k, build_seconds, n + len(db.subjects), load_seconds))
    print("machine: " + machine_line())
    print(table)
    print(extra)
    if args.write_docs:
        path = os.path.join(REPO, "docs", "benchmarks.md")
        with open(path, "w") as f:
            f.write(BENCH_DOC.format(machine=machine_line(), table=table, extra=extra))
        sys.stderr.write("bench: wrote %s\n" % path)


BENCH_DOC = """# Benchmarks

`make bench` measures Hyojo's native core beside the numpy/LAPACK call a user would reach for, on
the same data in one run, and prints the ratios (absolute times vary between machines; the ratios
are what to compare). Times are the best of several runs.

Machine: {machine}

{table}

{extra}

How to read it:

* **PCA.** Hyojo uses the snapshot method: with a few hundred samples of ~40,000 coordinates, the
  eigenvectors of the small n x n Gram matrix give the principal components. Its cost is about one
  Gram product (a single BLAS `ssyrk` call through Eigen's BLAS backend, OpenBLAS here) plus lifting
  the K kept eigenvectors back to vertex space, so it is within a small factor of the bare Gram
  product and far faster than a full SVD of the same matrix.
* **Generation.** One expression is X + S-bar + U f for K components, computed in one blocked pass
  written straight into the output array. It has to read the K basis rows and the mean besides
  the face, i.e. K + 2 times the bytes that a copy of the output reads, so a ratio of about K + 2
  to a memory copy is the floor; the rest is the Python call (a few microseconds).

Building a model from a 40-subject *scan* database end to end (320 raw scans registered one at a
time, each on both cores) takes about half an hour, so it is its own target, `make
bench-scan-model`; its last result is the section at the end.

The sections below come from `bench/bench_blender.py` (inside Blender) and
`bench/bench_registration.py`, run by the same `make bench`.
"""


if __name__ == "__main__":
    main()
