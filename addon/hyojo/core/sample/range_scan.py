"""A structured-light front scan imitated from a face mesh: what a range scanner would have written.

The scanner looks along -z at the posed face. Its image is a grid of GRID_PITCH_CM cells; each
cell sees the front-most surface along its ray (a z-buffer of area-weighted surface samples picks
the triangle, the ray meets that triangle's plane); cells seen through a gap onto a surface well
behind their neighbours are dropped; neighbouring cells are joined into triangles unless they span
a depth step (steep sides fall away, as in a real scan); depth noise is added. Colours are the
mesh's, interpolated where each ray lands. The result has its own topology and vertex count.
"""
from dataclasses import dataclass

import numpy as np

GRID_PITCH_CM = 0.08
SAMPLES = 600_000
MAX_DEPTH_STEP_CM = 0.5
HIDDEN_BEHIND_CM = 0.6   # a cell this far behind its neighbours' median saw through a gap


@dataclass(frozen=True)
class RangeScan:
    vertices: np.ndarray      # (N, 3) float32, same units and frame as the input
    faces: np.ndarray         # (T, 3) int32
    colours: np.ndarray       # (N, 3) float32


def triangles_of(face_offsets, face_indices):
    """Polygons as a fan of triangles (T, 3)."""
    sizes = np.diff(face_offsets)
    tris = []
    for k in range(3, sizes.max() + 1):
        starts = face_offsets[:-1][sizes == k]
        for j in range(1, k - 1):
            tris.append(np.stack([face_indices[starts], face_indices[starts + j], face_indices[starts + j + 1]], 1))
    return np.concatenate(tris).astype(np.int64)


def scan(vertices, triangles, colours, rng, noise_cm=0.02, pitch=GRID_PITCH_CM, samples=SAMPLES):
    """The front range scan of a posed mesh (cm); `rng` draws the samples and the noise."""
    v = np.asarray(vertices, np.float64)
    a, b, c = v[triangles[:, 0]], v[triangles[:, 1]], v[triangles[:, 2]]
    normal = np.cross(b - a, c - a)
    facing = normal[:, 2] > 1e-12          # back faces are not seen
    area = 0.5 * np.linalg.norm(normal, axis=1) * facing
    tri = rng.choice(len(triangles), samples, p=area / area.sum())
    u, w = rng.random(samples), rng.random(samples)
    flip = u + w > 1
    u[flip], w[flip] = 1 - u[flip], 1 - w[flip]
    points = a[tri] + u[:, None] * (b[tri] - a[tri]) + w[:, None] * (c[tri] - a[tri])
    origin = points[:, :2].min(0)
    cell = np.floor((points[:, :2] - origin) / pitch).astype(np.int64)
    width, height = cell[:, 0].max() + 1, cell[:, 1].max() + 1
    flat = cell[:, 1] * width + cell[:, 0]
    # Front-most sample per cell: sort by cell, then depth (nearest the scanner last).
    order = np.lexsort((points[:, 2], flat))
    last = np.r_[flat[order][1:] != flat[order][:-1], True]
    winners = order[last]
    cells, hit_tri = flat[winners], tri[winners]
    centre = (np.stack([cells % width, cells // width], 1) + 0.5) * pitch + origin
    n = normal[hit_tri]
    a_hit = a[hit_tri]
    depth = a_hit[:, 2] - (n[:, 0] * (centre[:, 0] - a_hit[:, 0]) + n[:, 1] * (centre[:, 1] - a_hit[:, 1])) / n[:, 2]
    grid = np.full(width * height, np.nan)
    grid[cells] = depth
    grid = _drop_seen_through_gaps(grid.reshape(height, width))
    hit = np.stack([centre[:, 0], centre[:, 1], depth], 1)
    bary = _barycentric(hit, a_hit, b[hit_tri], c[hit_tri])
    colour_grid = np.zeros((width * height, 3))
    corner_colours = np.asarray(colours, np.float64)[triangles[hit_tri]]
    colour_grid[cells] = np.clip((bary[:, :, None] * corner_colours).sum(1), 0, 1)
    return _triangulate(grid, colour_grid.reshape(height, width, 3), origin, pitch, rng, noise_cm)


def _drop_seen_through_gaps(grid):
    padded = np.pad(grid, 1, constant_values=np.nan)
    h, w = grid.shape
    neighbours = np.stack([padded[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
                           for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx])
    with np.errstate(all="ignore"):
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            median = np.nanmedian(neighbours, axis=0)
    grid = grid.copy()
    grid[median - grid > HIDDEN_BEHIND_CM] = np.nan
    return grid


def _barycentric(p, a, b, c):
    v0, v1, v2 = b - a, c - a, p - a
    d00, d01, d11 = (v0 * v0).sum(1), (v0 * v1).sum(1), (v1 * v1).sum(1)
    d20, d21 = (v2 * v0).sum(1), (v2 * v1).sum(1)
    denom = np.where(np.abs(d00 * d11 - d01 * d01) > 1e-30, d00 * d11 - d01 * d01, 1.0)
    s = (d11 * d20 - d01 * d21) / denom
    t = (d00 * d21 - d01 * d20) / denom
    return np.clip(np.stack([1 - s - t, s, t], 1), 0, 1)


def _triangulate(grid, colours, origin, pitch, rng, noise_cm):
    h, w = grid.shape
    valid = np.isfinite(grid)
    index = np.full((h, w), -1, np.int64)
    tris = []
    for (r0, c0), (r1, c1), (r2, c2) in (((0, 0), (0, 1), (1, 1)), ((0, 0), (1, 1), (1, 0))):
        z = [grid[r:h - 1 + r, c:w - 1 + c] for r, c in ((r0, c0), (r1, c1), (r2, c2))]
        ok = np.isfinite(z[0]) & np.isfinite(z[1]) & np.isfinite(z[2])
        with np.errstate(invalid="ignore"):
            ok &= (np.fmax(np.fmax(z[0], z[1]), z[2]) - np.fmin(np.fmin(z[0], z[1]), z[2])) <= MAX_DEPTH_STEP_CM
        rows, cols = np.nonzero(ok)
        tris.append(np.stack([(rows + r) * w + cols + c for r, c in ((r0, c0), (r1, c1), (r2, c2))], 1))
    tris = np.concatenate(tris)
    used = np.unique(tris)
    index.ravel()[used] = np.arange(len(used))
    rows, cols = used // w, used % w
    depth = grid.ravel()[used] + rng.normal(0.0, noise_cm, len(used))
    points = np.stack([origin[0] + (cols + 0.5) * pitch, origin[1] + (rows + 0.5) * pitch, depth], 1)
    assert valid.ravel()[used].all()
    return RangeScan(points.astype(np.float32), index.ravel()[tris].astype(np.int32),
                     colours.reshape(-1, 3)[used].astype(np.float32))
