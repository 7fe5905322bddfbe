"""Eyes, teeth, gums and tongue for a face in the face pack's skin topology.

A face made in the pack's topology (the sample faces, a registered scan, a face the model
generated) has no parts of its own. Its parts come from the pack, fitted to it:

* where: a similarity fit of the pack's generic skin to the face (its face region), then the
  identity weights that best explain the face's skin (ridge least squares over the pack's modes);
  the same weights place the parts, so eyes sit in this person's sockets and teeth in this mouth;
* how they move: each expression's skin displacement is explained by the pack's expression
  shapes (weights in 0..1, projected gradient on their Gram matrix), and the same weights move the
  parts, so the lower teeth and the tongue follow the jaw the model generated.

An artist's own mesh in another topology gets no parts from here (its own eyes and teeth, if it
has them, are its own objects).
"""
from dataclasses import dataclass

import numpy as np

from ..errors import HyojoError
from .face_fit import similarity_fit

# Identity weights are held near 0 (the generic face) with this ridge against the fit's residual
# (in units of one standard deviation squared per cm squared of skin residual summed over vertices).
IDENTITY_RIDGE = 1.0
EXPRESSION_ITERATIONS = 400


@dataclass(frozen=True)
class FaceParts:
    scale: float                 # pack frame -> face: x_face = scale * R @ x_pack + t
    rotation: np.ndarray         # (3, 3)
    translation: np.ndarray      # (3,)
    identity: np.ndarray         # (K,) identity weights of the face
    vertices: np.ndarray         # (P, 3) float32, the parts in the face's coordinates
    face_offsets: np.ndarray     # the parts' polygons, numbered from 0
    face_indices: np.ndarray
    regions: dict                # part name -> (first, end) within the parts' vertices


def _check_topology(pack, skin_vertices):
    skin_vertices = np.asarray(skin_vertices, np.float64)
    if skin_vertices.shape != (pack.skin_vertex_count, 3):
        raise HyojoError("eyes and teeth come from the face pack only for faces in its topology (%d vertices); "
                         "this face has %d" % (pack.skin_vertex_count, len(skin_vertices)))
    return skin_vertices


def fit_parts(pack, skin_vertices):
    """FaceParts placed in a face of the pack's skin topology (its own coordinates and scale)."""
    skin_vertices = _check_topology(pack, skin_vertices)
    skin = pack.skin_vertex_count
    face_first, face_end = pack.regions["face"]
    generic = pack.vertices[:skin].astype(np.float64)
    s, r, t = similarity_fit(generic[face_first:face_end], skin_vertices[face_first:face_end])
    in_pack = ((skin_vertices - t) @ r) / s
    modes = pack.identity_modes[:, :skin].reshape(pack.identity_mode_count, -1).astype(np.float64)
    residual = (in_pack - generic).ravel()
    gram = modes @ modes.T + IDENTITY_RIDGE * np.eye(len(modes))
    w = np.linalg.solve(gram, modes @ residual)
    parts = pack.vertices[skin:].astype(np.float64) + np.tensordot(w, pack.identity_modes[:, skin:], 1)
    offsets, indices = pack.face_offsets, pack.face_indices
    first_part_face = pack.skin_face_count
    part_offsets = offsets[first_part_face:] - offsets[first_part_face]
    part_indices = indices[offsets[first_part_face]:] - skin
    regions = {name: (a - skin, b - skin) for name, (a, b) in pack.regions.items() if a >= skin}
    return FaceParts(scale=float(s), rotation=np.asarray(r, np.float64), translation=np.asarray(t, np.float64),
                     identity=w, vertices=(s * parts @ np.asarray(r).T + t).astype(np.float32),
                     face_offsets=part_offsets.astype(np.int32), face_indices=part_indices.astype(np.int32),
                     regions=regions)


# The expression shapes' Gram matrix is the same for every key of every face: made once per pack
# (the live slider refreshes the parts' key on each change).
_expression_basis_of = {}


def _expression_basis(pack):
    cached = _expression_basis_of.get(id(pack))
    if cached is None or cached[0] is not pack:
        skin = pack.skin_vertex_count
        shapes = pack.expression_deltas[:, :skin].reshape(len(pack.expression_names), -1).astype(np.float64)
        gram = shapes @ shapes.T
        cached = (pack, shapes, gram, 1.0 / np.linalg.eigvalsh(gram)[-1])
        _expression_basis_of.clear()
        _expression_basis_of[id(pack)] = cached
    return cached[1:]


def expression_weights(pack, skin_displacement_in_pack_frame):
    """The pack's expression-shape weights (0..1) that best explain a skin displacement (pack frame)."""
    shapes, gram, step = _expression_basis(pack)
    target = shapes @ np.asarray(skin_displacement_in_pack_frame, np.float64).ravel()
    b = np.zeros(len(shapes))
    for _ in range(EXPRESSION_ITERATIONS):  # projected gradient: the box keeps the parts anatomical
        b = np.clip(b - step * (gram @ b - target), 0.0, 1.0)
    return b


def parts_displacement(pack, parts, skin_displacement):
    """The parts' displacement (P, 3, face coordinates) that goes with a skin displacement of the face."""
    return parts_displacement_in_frame(pack, parts.scale, parts.rotation, skin_displacement)


def parts_displacement_in_frame(pack, scale, rotation, skin_displacement):
    """parts_displacement for a face whose frame (x_face = scale * rotation @ x_pack + t) is known,
    without refitting the parts (a key refreshed after a strength change)."""
    rotation = np.asarray(rotation, np.float64)
    b = expression_weights(pack, (np.asarray(skin_displacement, np.float64) @ rotation) / scale)
    skin = pack.skin_vertex_count
    nonzero = np.nonzero(b > 1e-4)[0]
    delta = np.tensordot(b[nonzero], pack.expression_deltas[nonzero, skin:], 1) if len(nonzero) else \
        np.zeros((pack.vertex_count - skin, 3))
    return (scale * np.asarray(delta, np.float64) @ rotation.T).astype(np.float32)
