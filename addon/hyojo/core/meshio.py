"""Meshes and point clouds as numpy arrays, read and written by the native core (OpenMesh parsers)."""
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .. import native
from .errors import native_call


@dataclass
class Mesh:
    vertices: np.ndarray            # (V, 3) float32
    face_offsets: np.ndarray        # (F+1,) int32; polygon k = face_indices[offsets[k]:offsets[k+1]]
    face_indices: np.ndarray        # int32
    colors: Optional[np.ndarray] = None  # (V, 3) float32 in 0..1

    @property
    def vertex_count(self):
        return len(self.vertices)

    @property
    def face_count(self):
        return len(self.face_offsets) - 1


def read_mesh(path):
    data = native_call(native.load().read_mesh, str(path))
    return Mesh(data["vertices"], data["face_offsets"], data["face_indices"], data["colors"])


def write_mesh(path, vertices, face_offsets=None, face_indices=None, colors=None):
    """Write OBJ or PLY (by extension) atomically; faces optional (a point cloud)."""
    face_offsets = np.zeros(1, np.int32) if face_offsets is None else face_offsets
    face_indices = np.zeros(0, np.int32) if face_indices is None else face_indices
    native_call(native.load().write_mesh, str(path), np.asarray(vertices, np.float32).reshape(-1, 3),
                face_offsets, face_indices, colors)
