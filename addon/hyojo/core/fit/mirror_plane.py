"""The face's mirror plane: the landmarks on the face's middle (no twin) held on it, so a fit of an
asymmetric face or a hand's move does not tilt the frame the keys are written in."""
import numpy as np

from .landmark_names import MIDLINE


def midline_on_plane(landmarks, centre, normal):
    """A copy of `landmarks` (name -> xyz) with every MIDLINE landmark moved straight onto the
    plane through `centre` with `normal`; the others as they were."""
    centre = np.asarray(centre, np.float64)
    normal = np.asarray(normal, np.float64)
    length = np.linalg.norm(normal)
    if not length > 0:
        raise ValueError("the mirror plane's normal is zero")
    normal = normal / length
    out = dict(landmarks)
    for name in MIDLINE:
        if name in out:
            p = np.asarray(out[name], np.float64)
            out[name] = (p - (p - centre) @ normal * normal).tolist()
    return out
