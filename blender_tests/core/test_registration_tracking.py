"""Expressions tracked from the subject's registered neutral move like the true face does."""
import os

import numpy as np

from hyojo.core.meshio import read_mesh
from hyojo.core.scan.registration import read_landmarks, register_files


def _in_face_frame(points, truth):
    """File coordinates -> the generator's face frame (undoes the simulated scan pose), in mm."""
    return (np.asarray(points, float) - truth["t"]) @ truth["R"] / float(truth["scale"]) * 10.0


def test_tracked_expression_displacement_beats_independent_registration(scan_db_dir):
    template = read_mesh(os.path.join(scan_db_dir, "template.obj"))
    template_landmarks = read_landmarks(os.path.join(scan_db_dir, "template.landmarks.json"))
    files = {e: os.path.join(scan_db_dir, "s000", e + ".obj") for e in ("neutral", "a")}
    truth = {e: np.load(p[:-4] + ".truth.npz", allow_pickle=False) for e, p in files.items()}
    neutral = register_files(template, template_landmarks, files["neutral"])
    independent = register_files(template, template_landmarks, files["a"])
    tracked = register_files(template, template_landmarks, files["a"], initial_vertices=neutral["vertices_normalized"])

    face = slice(0, 9409)  # the ICT face region
    true_motion = (_in_face_frame(truth["a"]["truth_vertices"], truth["a"])
                   - _in_face_frame(truth["neutral"]["truth_vertices"], truth["neutral"]))[face]
    start = _in_face_frame(neutral["vertices"], truth["neutral"])[face]

    def motion_error(result):
        motion = _in_face_frame(result["vertices"], truth["a"])[face] - start
        return np.linalg.norm(motion - true_motion, axis=1)

    # Where the jaw opens the true motion is several mm; compare over the whole face region.
    e_independent, e_tracked = motion_error(independent), motion_error(tracked)
    assert e_tracked.mean() < 0.75 * e_independent.mean(), (e_tracked.mean(), e_independent.mean())
    assert e_tracked.mean() < 1.5, e_tracked.mean()
    # The start shape was re-posed on the scan by a small rigid motion (its frame came from other,
    # noisy landmarks), and the fit to the scan is as close as an independent registration's.
    assert np.linalg.det(np.asarray(tracked["initial_alignment"]["R"])) > 0.999
    assert tracked["report"]["mean_distance_mm"] < 0.2
