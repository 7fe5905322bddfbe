"""How much of the subjects' shape a shape prior must span: the neutral scans registered with the
first K of ICT-FaceKit's identity modes, against the true faces projected onto the same K modes.

The projection (least squares over the face region, the correspondence known) is the best K-mode
face. The ICP after the prior fit can still correct it along the normal, where the scan shows the
surface, but not along the surface in smooth skin, so the projection's sliding is the limit to
compare with. Errors are split into those two parts over the face vertices each scan covers.
"""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import make_face_db, write_docs_section  # noqa: E402
from bench_registration_accuracy import FACE_END, ICT_MODEL, covered, face_frame  # noqa: E402
from hyojo.core.fit.face_fit import vertex_normals  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.scan.registration import read_landmarks, register_files  # noqa: E402
from hyojo.core.scan.shape_prior import read_shape_prior  # noqa: E402

# (modes, prior weight): the benchmark's 30 and more, up to all 100 the scans are made from
PRIORS = ((30, 1.0), (50, 1.0), (70, 1.0), (100, 1.0), (100, 0.1))


def split_error(error_mm, normals):
    """(mean, 95th percentile, mean along the normal, mean along the surface) of (N, 3) errors."""
    along = (error_mm * normals).sum(axis=1)
    sliding = np.linalg.norm(error_mm - along[:, None] * normals, axis=1)
    e = np.linalg.norm(error_mm, axis=1)
    return np.array([e.mean(), np.percentile(e, 95), np.abs(along).mean(), sliding.mean()])


def measure(db, subjects):
    template = read_mesh(os.path.join(db, "template.obj"))
    template_landmarks = read_landmarks(os.path.join(db, "template.landmarks.json"))
    truths = {}
    for s in subjects:
        path = os.path.join(db, s, "neutral.obj")
        tn = np.load(path[:-4] + ".truth.npz", allow_pickle=False)
        scan = read_mesh(path)
        true_mm = face_frame(tn["truth_vertices"], tn)
        normals = vertex_normals(true_mm, template.face_offsets, template.face_indices)[:FACE_END]
        cov = covered(scan, tn)
        truths[s] = (path, tn, true_mm[:FACE_END], normals[cov], cov)
    rows = []
    for k, (modes, weight) in enumerate(PRIORS):
        prior = read_shape_prior(ICT_MODEL, template.vertex_count, template_landmarks[2], modes, weight=weight)
        basis_mm = prior.modes[:, :FACE_END].reshape(modes, -1).T.astype(np.float64) * 10.0
        mean_mm = prior.mean[:FACE_END].astype(np.float64) * 10.0
        registered, best = [], []
        for i, s in enumerate(subjects):
            path, tn, true_mm, normals, cov = truths[s]
            r = register_files(template, template_landmarks, path, shape_prior=prior)
            registered.append(split_error((face_frame(r["vertices"], tn)[:FACE_END] - true_mm)[cov], normals))
            offset = (true_mm - mean_mm).ravel()
            w = np.linalg.lstsq(basis_mm, offset, rcond=None)[0]
            best.append(split_error((basis_mm @ w - offset).reshape(-1, 3)[cov], normals))
            sys.stderr.write("\rbench: prior %d/%d, subject %d/%d   " % (k + 1, len(PRIORS), i + 1, len(subjects)))
            sys.stderr.flush()
        rows.append((modes, weight, np.array(registered), np.array(best)))
    sys.stderr.write("\n")
    return rows


def report_lines(rows, subjects, seconds):
    def spread(values):
        return "%.2f (%.2f-%.2f)" % (values.mean(), values.min(), values.max())
    lines = ["Measured by `bench/bench_prior_span.py` (%d neutral scans of `make_face_db.py --kind scan`, seed 0; "
             "%.0f s), over the face vertices each scan covers: the mean over the scans (their range). *Sliding*: "
             "the mean error along the true surface; the registered faces' error along the normal is only "
             "%.2f-%.2f mm. *Projection*: the true face projected onto the prior's modes, the correspondence "
             "known; its sliding is what those modes cannot express, which the scan's surface does not show." % (
                 len(subjects), seconds, min(r[2][:, 2].mean() for r in rows), max(r[2][:, 2].mean() for r in rows)),
             "",
             "| shape prior | registered, mean | registered, 95th percentile | registered, sliding | projection, sliding |",
             "|---|---:|---:|---:|---:|"]
    for modes, weight, registered, best in rows:
        name = "first %d ICT modes" % modes if modes < 100 else "all 100 ICT modes (the scans' own)"
        if weight != 1.0:
            name += ", prior weight %g" % weight
        lines.append("| %s | %s mm | %s mm | %s mm | %s |" % (
            name, spread(registered[:, 0]), spread(registered[:, 1]), spread(registered[:, 3]),
            "0 (exact)" if modes == 100 else spread(best[:, 3]) + " mm"))
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--subjects", type=int, default=6)
    ap.add_argument("--write-docs", action="store_true")
    args = ap.parse_args()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        db = make_face_db(os.path.join(tmp, "scans"), args.subjects, "--kind", "scan")
        subjects = sorted(d for d in os.listdir(db) if os.path.isdir(os.path.join(db, d)))
        rows = measure(db, subjects)
    lines = report_lines(rows, subjects, time.perf_counter() - t0)
    print("\n".join(lines))
    if args.write_docs:
        write_docs_section("prior span", lines, doc="registration.md")


if __name__ == "__main__":
    main()
