"""Heads as an artist brings them, for the automatic landmarks' tests and benchmark: a person of
the face pack turned, scaled and moved at random, and remeshed into a topology of its own
(subdivided, or decimated by vertex clustering), with the true landmarks carried along."""
from dataclasses import dataclass

import numpy as np

from .range_scan import triangles_of


@dataclass
class Head:
    vertices: np.ndarray      # (N, 3) float32, the mesh's own coordinates
    face_offsets: np.ndarray  # (F + 1,) int32
    face_indices: np.ndarray  # int32
    landmarks: dict           # name -> xyz, the truth, in the mesh's coordinates
    scale: float              # mesh units per pack unit (cm)


def random_rotation(rng):
    q, upper = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(upper))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def posed(vertices, landmarks, rng, log10_scale=(-2.0, 2.0)):
    """(vertices, landmarks, scale): turned to a random orientation, scaled by 10^U(log10_scale)
    and moved by up to a few head sizes."""
    r = random_rotation(rng)
    scale = float(10.0 ** rng.uniform(*log10_scale))
    t = rng.normal(size=3) * 50.0 * scale
    move = lambda p: scale * np.asarray(p, np.float64) @ r.T + t  # noqa: E731
    return (move(vertices).astype(np.float32), {n: move(p).tolist() for n, p in landmarks.items()}, scale)


def pack_head(pack, identity, rng, log10_scale=(-2.0, 2.0)):
    """A Head of the pack's skin (its own topology) for identity weights, posed at random."""
    skin = pack.face(identity)[:pack.skin_vertex_count]
    offsets, indices = pack.skin_faces()
    vertices, landmarks, scale = posed(skin, pack.landmarks(skin), rng, log10_scale)
    return Head(vertices, offsets, indices, landmarks, scale)


def subdivided(vertices, face_offsets, face_indices):
    """One linear subdivision (a corner, two edge midpoints and the centre per quad), each quad
    then split in two triangles: the same surface in a denser topology of its own."""
    vertices = np.asarray(vertices, np.float64)
    offsets, indices = np.asarray(face_offsets, np.int64), np.asarray(face_indices, np.int64)
    sizes = np.diff(offsets)
    face_of = np.repeat(np.arange(len(sizes)), sizes)
    position = np.arange(len(indices)) - offsets[face_of]
    following = indices[offsets[face_of] + (position + 1) % sizes[face_of]]
    edges = np.sort(np.stack([indices, following], axis=1), axis=1)
    unique, edge_of = np.unique(edges, axis=0, return_inverse=True)
    edge_of = edge_of.ravel()
    centres = np.zeros((len(sizes), 3))
    np.add.at(centres, face_of, vertices[indices])
    centres /= sizes[:, None]
    n, e = len(vertices), len(unique)
    new_vertices = np.concatenate([vertices, 0.5 * (vertices[unique[:, 0]] + vertices[unique[:, 1]]), centres])
    previous = offsets[face_of] + (position - 1) % sizes[face_of]
    corner, after, before, centre = indices, n + edge_of, n + edge_of[previous], n + e + face_of
    triangles = np.concatenate([np.stack([corner, after, centre], 1), np.stack([corner, centre, before], 1)])
    return _triangle_mesh(new_vertices, triangles)


def clustered(vertices, face_offsets, face_indices, target_vertices):
    """Decimation by vertex clustering: vertices merged per cell of a grid sized to leave about
    `target_vertices`, triangles between three cells kept; a topology of its own."""
    vertices = np.asarray(vertices, np.float64)
    triangles = triangles_of(np.asarray(face_offsets, np.int64), np.asarray(face_indices, np.int64))
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    cell = float(np.prod(hi - lo) / target_vertices) ** (1.0 / 3.0)
    for _ in range(30):  # a few halvings of the cell size's error get within a few per cent
        keys = np.floor((vertices - lo) / cell).astype(np.int64)
        _, cluster = np.unique(keys, axis=0, return_inverse=True)
        count = cluster.max() + 1
        if abs(count - target_vertices) < 0.05 * target_vertices:
            break
        cell *= (count / target_vertices) ** 0.5
    cluster = cluster.ravel()
    merged = np.zeros((count, 3))
    np.add.at(merged, cluster, vertices)
    merged /= np.bincount(cluster, minlength=count)[:, None]
    t = cluster[triangles]
    t = t[(t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])]
    _, first_of_each = np.unique(np.sort(t, axis=1), axis=0, return_index=True)
    return _triangle_mesh(merged, t[np.sort(first_of_each)])


def _triangle_mesh(vertices, triangles):
    used = np.unique(triangles)
    renumber = np.full(len(vertices), -1, np.int64)
    renumber[used] = np.arange(len(used))
    return (np.ascontiguousarray(vertices[used], np.float32),
            np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int32),
            renumber[triangles].ravel().astype(np.int32))


def remeshed(head, kind, target_vertices=5000):
    """The Head with its mesh "subdivided" or "decimated" (to about target_vertices); the pose
    and the true landmarks stay."""
    if kind == "subdivided":
        mesh = subdivided(head.vertices, head.face_offsets, head.face_indices)
    elif kind == "decimated":
        mesh = clustered(head.vertices, head.face_offsets, head.face_indices, target_vertices)
    else:
        raise ValueError("remeshed: kind is 'subdivided' or 'decimated', not %r" % kind)
    return Head(*mesh, head.landmarks, head.scale)
