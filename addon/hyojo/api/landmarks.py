"""Landmarks on an artist's mesh: placed automatically (the face pack's template fitted to the
mesh), snapped onto its surface, and mirrored across the face's plane."""
import numpy as np

from ..blender import mesh_arrays, shape_keys
from ..blender.landmarks import (WARNING_PROPERTY, landmarks_from_empties, set_landmarks, store_symmetry)
from ..core.errors import HyojoError
from ..core.fit.auto_landmarks import place_landmarks
from ..core.fit.landmark_names import PLACED_LANDMARKS
from ..core.fit.landmark_snap import snap_to_surface
from ..core.fit.mirror_plane import midline_on_plane

# A landmark empty's size, as a share of the mesh's bounding-box diagonal.
LANDMARK_SIZE = 0.01


def _mesh_arrays(obj):
    if obj is None or obj.type != "MESH":
        raise HyojoError("choose the face's mesh object")
    vertices = mesh_arrays.vertex_positions(obj.data) if obj.data.shape_keys is None else shape_keys.basis_positions(obj)
    offsets, indices = mesh_arrays.polygons(obj.data)
    if len(offsets) < 2:
        raise HyojoError("%s has no polygons; landmarks need the face's surface" % obj.name)
    return vertices, offsets, indices


def _collections(obj, scene):
    return [obj.users_collection[0] if obj.users_collection else scene.collection]


def auto_place_landmarks(obj, scene, progress=None):
    """Finds the face on `obj`'s mesh and puts the landmark empties there (moving ones it has).
    Returns the AutoLandmarks (its .warning, when the fit is doubtful, is kept on the object and
    shown before keys are written). Nothing in the scene changes when it fails."""
    vertices, offsets, indices = _mesh_arrays(obj)
    found = place_landmarks(vertices, offsets, indices, progress=progress)
    points = midline_on_plane({n: found.landmarks[n] for n in PLACED_LANDMARKS}, found.mirror_centre,
                              found.mirror_normal)
    diagonal = float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0)))
    set_landmarks(obj, points, LANDMARK_SIZE * diagonal, _collections(obj, scene))
    store_symmetry(obj, found.mirror_centre, found.mirror_normal)
    if found.warning:
        obj[WARNING_PROPERTY] = found.warning
    elif WARNING_PROPERTY in obj:
        del obj[WARNING_PROPERTY]
    return found


def snap_landmarks_to_surface(obj):
    """Every landmark empty of `obj` onto the mesh's closest surface point (pupils over open eye
    sockets between their eye corners). Returns how many moved."""
    vertices, offsets, indices = _mesh_arrays(obj)
    snapped = snap_to_surface(landmarks_from_empties(obj), vertices, offsets, indices)
    set_landmarks(obj, snapped, 0.0, [])
    return len(snapped)


def landmark_warning(obj):
    """The doubtful-fit warning Auto Place left on `obj`, or None."""
    value = obj.get(WARNING_PROPERTY) if obj is not None else None
    return str(value) if value else None
