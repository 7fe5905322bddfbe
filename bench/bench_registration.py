"""Registration speed: seconds per scan at ~100k and ~400k points (one midpoint subdivision of a
simulated range scan), and how the time grows; and one scan tracked from the subject's registered
neutral; and the ~100k scan again with Eigen's AMD ordering of the NICP's normal equations instead
of the default nested dissection; and a 2-subject database (16 scans) registered one subject at a
time and one per core; and the ICP's factorisation and solve on the template's normal equations,
supernodal against Eigen's SimplicialLDLT (build/cpp_tests/bench_sparse_cholesky). Appends a
section to docs/benchmarks.md with --write-docs."""
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import REPO, make_face_db, subdivide, write_docs_section  # noqa: E402
from hyojo import native  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.scan.parallel import available_cores  # noqa: E402
from hyojo.core.scan.registration import read_landmarks, register_database, register_files, tracking_options  # noqa: E402


def sparse_cholesky_rows(template_path):
    """The C++ timing of the ICP's factorisation and solve (its table rows), on one core: the
    registration runs it on one core per subject."""
    program = os.path.join(REPO, "build", "cpp_tests", "bench_sparse_cholesky")
    if not os.path.exists(program):
        return ["| the ICP's factorisation against Eigen's SimplicialLDLT | not measured: %s is not built | - | - |"
                % os.path.relpath(program, REPO)]
    environment = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    run = subprocess.run([program, template_path, "7"], check=True, capture_output=True, text=True, env=environment)
    return run.stdout.strip().splitlines()


def main():
    with tempfile.TemporaryDirectory() as tmp:
        make_face_db(tmp, 2, "--kind", "scan")
        cholesky_lines = sparse_cholesky_rows(os.path.join(tmp, "template.obj"))
        database_seconds = {}
        parallel_jobs = min(available_cores(), 2)  # one per subject at most
        for jobs in sorted({1, parallel_jobs}):
            t = time.perf_counter()
            register_database(tmp, os.path.join(tmp, "template.obj"), os.path.join(tmp, "template.landmarks.json"),
                              jobs=jobs)
            database_seconds[jobs] = time.perf_counter() - t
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

    def seconds_to_register(v, f, nested_dissection=True):
        offsets = np.arange(0, 3 * len(f) + 1, 3, dtype=np.int32)
        options = native.load().RegistrationOptions(template_units=tunits, scan_units=units)
        options.nicp.nested_dissection = nested_dissection
        t = time.perf_counter()
        native.load().register_scan(template.vertices, template.face_offsets, template.face_indices, tnames, tpoints,
                                    v.astype(np.float32), offsets, f.astype(np.int32).ravel(), None, names, points,
                                    options)
        return time.perf_counter() - t

    n1, t1 = len(v), seconds_to_register(v, f)
    amd_seconds = seconds_to_register(v, f, nested_dissection=False)
    v, f = subdivide(v, f)
    n2, t2 = len(v), seconds_to_register(v, f)
    growth = np.log(t2 / t1) / np.log(n2 / n1)
    lines = ["| registration of one scan onto the %d-vertex template | %d points: %.2f s | %d points: %.2f s | "
             "%.2fx time for %.1fx points (exponent %.2f) |" % (template.vertex_count, n1, t1, n2, t2, t2 / t1, n2 / n1, growth),
             "| the same scan tracked from the subject's registered neutral (rigid alignment, surface warp, ICP; with reading the file) | "
             "%d points: %.2f s | - | %.2fx the independent registration |" % (n1, tracked_seconds, tracked_seconds / t1),
             "| the same registration with Eigen's AMD ordering of the ICP's equations instead of nested dissection | "
             "%d points: %.2f s | - | %.2fx the time with nested dissection |" % (n1, amd_seconds, amd_seconds / t1)]
    if parallel_jobs > 1:
        parallel = database_seconds[parallel_jobs]
        lines.append("| a 2-subject database (16 scans, tracked) registered %d subjects at a time, each scan on %d core(s) | "
                     "%.2f s per scan | - | %.2fx faster than one subject at a time on all cores (%.2f s per scan) |"
                     % (parallel_jobs, available_cores() // parallel_jobs, parallel / 16, database_seconds[1] / parallel,
                        database_seconds[1] / 16))
    print("\n".join(lines + cholesky_lines))
    if "--write-docs" in sys.argv:
        write_docs_section("registration bench", ["| Hyojo | ~100k | ~400k | growth |", "|---|---:|---:|---:|"] + lines)
        write_docs_section("sparse cholesky bench", ["| Hyojo, one core | time | reference | time | ratio |",
                                                     "|---|---:|---|---:|---|"] + cholesky_lines)


main()
