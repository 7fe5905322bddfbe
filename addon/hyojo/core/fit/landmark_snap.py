"""Landmarks moved onto a mesh's surface in one go: each to its closest surface point, and a pupil
over an open eye socket (no surface near it) to the middle of its snapped eye corners."""
import numpy as np

from ... import native
from ..errors import HyojoError, native_call
from .landmark_names import EYE_CORNERS

# A pupil whose closest surface point is farther than this share of its eye's width has no
# eyeball under it: the socket is open and the surface found would be its rim.
OPEN_SOCKET_SHARE = 0.25


def closest_points(vertices, face_offsets, face_indices, points):
    """(closest points (P, 3), distances (P,)) on the polygon mesh."""
    vertices = np.ascontiguousarray(vertices, np.float32).reshape(-1, 3)
    hit = native_call(native.load().bind_to_surface, vertices, np.asarray(face_offsets, np.int32),
                      np.asarray(face_indices, np.int32), np.ascontiguousarray(points, np.float32).reshape(-1, 3))
    return (vertices[hit["vertices"]] * hit["weights"][..., None]).sum(axis=1), hit["distance"]


def snap_to_surface(landmarks, vertices, face_offsets, face_indices):
    """{name: xyz} with every landmark on the surface (pupils over open sockets between their corners)."""
    if not landmarks:
        return {}
    if face_offsets is None or len(face_offsets) < 2:
        raise HyojoError("the mesh has no polygons to snap the landmarks onto")
    names = list(landmarks)
    snapped, distance = closest_points(vertices, face_offsets, face_indices, [landmarks[n] for n in names])
    out = {n: snapped[k].tolist() for k, n in enumerate(names)}
    for k, name in enumerate(names):
        corners = EYE_CORNERS.get(name)
        if corners is None or not all(c in out for c in corners):
            continue
        a, b = (np.array(out[c]) for c in corners)
        if distance[k] > OPEN_SOCKET_SHARE * np.linalg.norm(a - b):
            out[name] = (0.5 * (a + b)).tolist()
    return out
