"""The simulated scan database as the scan tests use it: its template on the command line, and what
the scans really are (make_face_db.py --kind scan writes SCAN.truth.npz beside each scan: the true
vertices in the ICT topology, the pose it put the face in, the blendshape weights it used)."""
import os

import numpy as np

from hyojo.core.meshio import read_mesh

FACE = slice(0, 9409)   # the ICT topology's face region: its first 9409 vertices
MM_PER_CM = 10.0        # the corpus is in centimetres; the tests' tolerances are in millimetres
SEEN_CM = 0.2           # a true vertex was seen by the scan when a scan point lies this close (2 mm)
SUBSAMPLE = 7           # every 7th face vertex: enough for a mean, and the brute-force search stays quick


def template_args(db):
    """bin/hyojo's --template and --template-landmarks for the database's own template."""
    return ["--template", os.path.join(db, "template.obj"), "--template-landmarks",
            os.path.join(db, "template.landmarks.json")]


def scan_file(db, expression, subject="s000"):
    return os.path.join(db, subject, expression + ".obj")


def truth_of(scan_path):
    return np.load(str(scan_path)[:-4] + ".truth.npz", allow_pickle=False)


def in_face_frame(points, truth):
    """Scan-file coordinates -> the generator's face frame (its simulated pose undone), in mm."""
    return (np.asarray(points, float) - truth["t"]) @ truth["R"] / float(truth["scale"]) * MM_PER_CM


def face_sample():
    """The face vertices the seen-masked errors are taken over."""
    return slice(FACE.start, FACE.stop, SUBSAMPLE)


def seen_by(scan_path, true_points):
    """Which of `true_points` the scan saw (a scan point within SEEN_CM); brute force."""
    scan = read_mesh(scan_path).vertices
    return np.array([np.min(np.sum((scan - p) ** 2, axis=1)) for p in true_points]) <= SEEN_CM ** 2
