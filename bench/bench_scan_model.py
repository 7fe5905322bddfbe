"""End to end: a model from a 40-subject simulated scan database (320 raw scans registered onto the
template, then PCA, transfer vectors, classifier). Slow (about 12 minutes on 2 cores), so it is
its own target: make bench-scan-model. Appends a section to docs/benchmarks.md with --write-docs."""
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import make_face_db, write_docs_section  # noqa: E402
from hyojo.core.model.model import build_model  # noqa: E402
from hyojo.core.progress import ProgressLine  # noqa: E402
from hyojo.core.scan.registration import register_database  # noqa: E402


def main():
    subjects = int(os.environ.get("SUBJECTS", "40"))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        make_face_db(tmp, subjects, "--kind", "scan", "--format", "ply")
        t1 = time.perf_counter()
        db, reports, failures = register_database(tmp, os.path.join(tmp, "template.obj"),
                                                  os.path.join(tmp, "template.landmarks.json"),
                                                  progress=ProgressLine("bench: registering"), skip_failed=True)
        t2 = time.perf_counter()
        model = build_model(db)
        t3 = time.perf_counter()
    line = ("| model from a %d-subject scan database (%d scans, %d failed) | %.0f s end to end | registration %.0f s "
            "(%.2f s per scan) | model %.2f s | K=%d, classifier CV %.1f%% |"
            % (subjects, len(reports) + len(failures), len(failures), t3 - t1, t2 - t1, (t2 - t1) / max(len(reports), 1),
               t3 - t2, model.info()["components"], 100 * model.info()["classifier"]["cv_accuracy"]))
    print(line)
    print("(making the scans themselves: %.0f s)" % (t1 - t0))
    if "--write-docs" in sys.argv:
        write_docs_section("scan model bench", ["| Hyojo | total | registration | model | result |", "|---|---:|---:|---:|---|", line])


main()
