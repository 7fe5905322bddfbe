"""Landmarks that place themselves: the face pack's template found on a head mesh in any
orientation, size and position, fitted with its shape prior, and the landmarks read off the fit.

1. Frame: the mesh's and the template's area-weighted principal axes give 24 candidate rotations
   (every signed permutation of the axes that is a rotation), so no guess is made about which
   axis is up or which way the face looks; the head's size gives the scale.
2. Each candidate is refined by a similarity ICP (template -> mesh and mesh -> template, the worst
   matches trimmed) and scored by its residual: the nose, the chin and the neck make the right
   one clearly the best (the ambiguities of up/down and front/back cost centimetres).
3. The template, with the pack's identity modes as its shape prior, is registered onto the mesh
   (in the template's frame and units) and the landmarks are the pack's, read off the fit.

The registration's residual is returned with the landmarks; a fit far from the surface is a
warning the caller shows before anything is written, never a silent success.
"""
from dataclasses import dataclass, field
from itertools import permutations, product
from typing import Dict, List

import numpy as np

from ... import native
from ..errors import HyojoError, native_call
from ..face_pack import load_face_pack
from ..sample.range_scan import triangles_of
from ..scan.pack_template import PRIOR_MODES
from ..scan.units import MM_PER_UNIT
from .face_fit import similarity_fit

# The template's outer skin (face, head and neck): the mouth socket is inside the head and an
# artist's mesh may lack it, so it takes part in neither the alignment nor the data term.
OUTER_REGIONS = ("face", "head_and_neck")
# Points each side of the ICP: a couple of hundred tell the 24 starts apart after a few steps
# (nearest samples, by brute force; on 8 heads the right start ranked first or second after 4
# steps on 200 points as after 12 on 600), the best few go on with more points, and a few thousand
# closest points on the surfaces then fix the best starts' pose.
SCORING_POINTS = 200
SCORING_ITERATIONS = 4
SCORED_CANDIDATES = 4
CANDIDATE_POINTS = 600
CANDIDATE_ITERATIONS = 8
REFINE_POINTS = 2000
REFINE_ITERATIONS = 8
REFINED_CANDIDATES = 2
# The worst share of matches in each direction is left out: hair, shoulders, eyeballs, a mouth
# socket the template does not have, or the template's neck beyond a cropped mesh.
TRIM = 0.2
# Above these the fit, and so the landmarks, are not to be trusted (measured, docs/addon.md): heads
# of every topology bend the prior's face by 1-2 mm (90th percentile) and leave 16-20% of the
# template unmatched (the neck's end, the inner lips); a sphere bends it 8 mm and leaves 34%.
WARN_BEND_MM = 4.0
WARN_UNMATCHED = 0.3
BEND_QUANTILE = 0.9
# After the prior's fit, a short non-rigid ICP takes the fit onto the details the prior lacks;
# the registration's full schedule (six stages) moved the landmarks by under 0.1 mm for twice the
# time. One stage would halve this fit's time again, but on 4 heads it lost 0.03-0.08 mm of median
# landmark error (0.6-0.9 mm) and on 8 a tenth of the keys' agreement.
NICP_STIFFNESS = (20.0, 5.0, 2.0)
SEED = 0


@dataclass
class AutoLandmarks:
    landmarks: Dict[str, List[float]]     # name -> xyz in the mesh's coordinates
    scale: float                          # mesh units per template unit (cm)
    rotation: np.ndarray                  # (3, 3) template frame -> mesh frame
    translation: np.ndarray               # (3,)
    alignment_mm: float                   # trimmed similarity-ICP residual, template units in mm
    bend_mm: float                        # how far the ICP bent the prior's face (90th percentile)
    unmatched_fraction: float             # of the template's vertices, no mesh surface in reach
    fitted: np.ndarray = field(repr=False, default=None)  # (V, 3) fitted skin, mesh coordinates
    # The face's mirror plane (a point on it and its unit normal, mesh coordinates): the template's
    # x = 0 carried by a similarity fit of the template's face to the fitted one. (The alignment's
    # own frame is not it: the prior's fit still moves the face by up to a centimetre.)
    mirror_centre: np.ndarray = field(repr=False, default=None)
    mirror_normal: np.ndarray = field(repr=False, default=None)

    @property
    def warning(self):
        """A sentence for the artist when the fit does not lie on the mesh, else None."""
        if self.bend_mm > WARN_BEND_MM:
            return ("the automatic landmarks may be wrong: the template had to bend %.1f mm (above %.1f mm) to lie "
                    "on the mesh, which a face does not need; check the landmarks before generating keys"
                    % (self.bend_mm, WARN_BEND_MM))
        if self.unmatched_fraction > WARN_UNMATCHED:
            return ("the automatic landmarks may be wrong: %.0f%% of the template found no surface of the mesh "
                    "(above %.0f%%); check the landmarks before generating keys"
                    % (100 * self.unmatched_fraction, 100 * WARN_UNMATCHED))
        return None


def _triangles(face_offsets, face_indices):
    offsets = np.asarray(face_offsets, np.int64)
    sizes = np.diff(offsets)
    if len(sizes) == 0 or (sizes < 3).any():
        raise HyojoError("the mesh needs polygons of at least 3 corners to place landmarks on")
    return triangles_of(offsets, np.asarray(face_indices, np.int64))


def _surface_samples(vertices, triangles, count, rng):
    """`count` points spread over the surface by area (random triangles, random barycentres)."""
    a, b, c = (vertices[triangles[:, i]].astype(np.float64) for i in range(3))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    if not area.sum() > 0:
        raise HyojoError("the mesh has no area; landmarks need a surface")
    chosen = rng.choice(len(area), size=count, p=area / area.sum())
    u, v = rng.random(count), rng.random(count)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    return a[chosen] + u[:, None] * (b[chosen] - a[chosen]) + v[:, None] * (c[chosen] - a[chosen])


def _principal_frame(points):
    centre = points.mean(axis=0)
    values, vectors = np.linalg.eigh(np.cov((points - centre).T))
    return centre, vectors[:, ::-1], float(np.sqrt(values.sum()))


def _axis_rotations():
    """The 24 signed permutation matrices that are rotations."""
    out = []
    for order in permutations(range(3)):
        for signs in product((1.0, -1.0), repeat=3):
            p = np.zeros((3, 3))
            p[np.arange(3), order] = signs
            if np.linalg.det(p) > 0:
                out.append(p)
    return out


class _Samples:
    """Nearest points among a few hundred surface samples, by brute force: cheap enough to try every
    candidate orientation, where closest points on the surface would cost a search tree each time."""

    def __init__(self, points):
        self.points = np.asarray(points, np.float64)
        self.squared = (self.points ** 2).sum(axis=1)

    def closest(self, points):
        d2 = (points ** 2).sum(axis=1)[:, None] + self.squared[None, :] - 2.0 * points @ self.points.T
        nearest = d2.argmin(axis=1)
        return self.points[nearest], np.sqrt(np.maximum(d2[np.arange(len(points)), nearest], 0.0))


class _Surface:
    """Closest points on a polygon mesh (the native closest-point structure, built once and asked
    at every step of the ICP)."""

    def __init__(self, vertices, face_offsets, face_indices):
        self.vertices = np.ascontiguousarray(vertices, np.float32)
        self.index = native_call(native.load().ClosestPointIndex, self.vertices,
                                 np.ascontiguousarray(face_offsets, np.int32),
                                 np.ascontiguousarray(face_indices, np.int32))

    def closest(self, points):
        hit = native_call(self.index.bind, np.ascontiguousarray(points, np.float32))
        corners = self.vertices[hit["vertices"]].astype(np.float64)
        return (corners * hit["weights"][..., None]).sum(axis=1), hit["distance"].astype(np.float64)


def _trimmed(distance):
    return distance <= np.quantile(distance, 1.0 - TRIM)


def _similarity_icp(template_points, mesh_points, template_surface, mesh_surface, s, r, t, iterations):
    """Similarity (s, R, t: template -> mesh) refined by ICP, mesh -> template and, given a
    mesh_surface, template -> mesh too; returns it and the trimmed RMS residual in template units."""
    residual = np.inf
    for _ in range(iterations):
        back = ((mesh_points - t) @ r) / s
        on_template, d_backward = template_surface.closest(back)
        keep_b = _trimmed(d_backward)
        source, target, residuals = [on_template[keep_b]], [mesh_points[keep_b]], [d_backward[keep_b]]
        if mesh_surface is not None:
            on_mesh, d_forward = mesh_surface.closest(s * template_points @ r.T + t)
            keep_f = _trimmed(d_forward)
            source.append(template_points[keep_f])
            target.append(on_mesh[keep_f])
            residuals.append(d_forward[keep_f] / s)
        s, r, t = similarity_fit(np.concatenate(source), np.concatenate(target))
        residual = float(np.sqrt((np.concatenate(residuals) ** 2).mean()))
    return s, r, t, residual


def align_template(vertices, face_offsets, face_indices, pack=None, progress=None):
    """(s, R, t, residual): the similarity that puts the pack's template onto the mesh, found from
    the geometry alone; residual is the trimmed RMS distance in template units."""
    pack = pack or load_face_pack()
    rng = np.random.default_rng(SEED)
    vertices = np.asarray(vertices, np.float64).reshape(-1, 3)
    if len(vertices) < 4 or not np.isfinite(vertices).all():
        raise HyojoError("the mesh needs at least 4 finite vertices to place landmarks on")
    template, offsets, indices = outer_template(pack)
    template_surface = _Surface(template, offsets, indices)
    mesh_samples = _surface_samples(vertices, _triangles(face_offsets, face_indices), REFINE_POINTS, rng)
    template_samples = _surface_samples(template, _triangles(offsets, indices), REFINE_POINTS, rng)
    mesh_centre, mesh_axes, mesh_size = _principal_frame(mesh_samples)
    template_centre, template_axes, template_size = _principal_frame(template_samples)
    s0 = mesh_size / template_size
    progress_done = 0.0
    starts = []
    for p in _axis_rotations():
        r0 = mesh_axes @ p @ template_axes.T
        starts.append((s0, r0, mesh_centre - s0 * r0 @ template_centre))
    # Every start scored on few points, then the best few refined on more: the wrong orientations
    # are centimetres off after a few steps, and the right one need not be found exactly yet.
    for points, iterations, keep, share in ((SCORING_POINTS, SCORING_ITERATIONS, SCORED_CANDIDATES, 0.2),
                                            (CANDIDATE_POINTS, CANDIDATE_ITERATIONS, REFINED_CANDIDATES, 0.3)):
        few_t, few_m = template_samples[:points], mesh_samples[:points]
        few_template, few_mesh = _Samples(few_t), _Samples(few_m)
        tried = []
        for k, (s, r, t) in enumerate(starts):
            tried.append(_similarity_icp(few_t, few_m, few_template, few_mesh, s, r, t, iterations))
            if progress:
                progress(progress_done + share * (k + 1) / len(starts), "finding the face's orientation")
        tried.sort(key=lambda fit: fit[3])
        starts = [fit[:3] for fit in tried[:keep]]
        progress_done += share
    best = None
    for k, (s, r, t) in enumerate(starts):
        # One way only: the template's surface is the same size whatever the mesh, while a search
        # structure over a 100k-vertex mesh would be rebuilt on every call.
        fit = _similarity_icp(template_samples, mesh_samples, template_surface, None, s, r, t, REFINE_ITERATIONS)
        if best is None or fit[3] < best[3]:
            best = fit
        if progress:
            progress(0.5 + 0.2 * (k + 1) / REFINED_CANDIDATES, "aligning the template")
    return best


def outer_template(pack):
    """(vertices, face offsets, face indices) of the template's skin without the mouth socket."""
    end = max(pack.regions[name][1] for name in OUTER_REGIONS)
    offsets, indices = pack.skin_faces()
    keep = np.maximum.reduceat(indices, offsets[:-1]) < end
    sizes = np.diff(offsets)[keep]
    corners = np.repeat(keep, np.diff(offsets))
    return (pack.vertices[:end].astype(np.float64), np.concatenate([[0], np.cumsum(sizes)]).astype(np.int32),
            indices[corners].astype(np.int32))


def place_landmarks(vertices, face_offsets, face_indices, pack=None, progress=None):
    """AutoLandmarks for a head mesh (vertices (N, 3) and polygons in its own coordinates)."""
    pack = pack or load_face_pack()
    vertices = np.asarray(vertices, np.float64).reshape(-1, 3)
    s, r, t, residual = align_template(vertices, face_offsets, face_indices, pack, progress)
    # Register in the template's frame and units, so every registration setting means what it says.
    in_template = ((vertices - t) @ r) / s
    skin = pack.vertices[:pack.skin_vertex_count]
    offsets, indices = pack.skin_faces()
    landmarks = pack.landmarks(skin)
    names = list(landmarks)
    points = np.array([landmarks[n] for n in names], np.float32)
    lib = native.load()
    options = lib.RegistrationOptions(template_units=pack.units, scan_units=pack.units,
                                      data_vertex_count=max(pack.regions[n][1] for n in OUTER_REGIONS))
    # The landmarks given are the aligned template's own: they fix the frame but say nothing of
    # this person, so they must not pull the fit.
    options.nicp = lib.NicpOptions(landmark_weight=[0.0], stiffness=list(NICP_STIFFNESS))
    options.shape_prior_options = lib.ShapePriorOptions(landmark_weight=0.0)
    options.coarse_tps = False
    options.surface_warp = False

    def registration_progress(x, what):
        if progress:
            progress(0.7 + 0.3 * x, "fitting the template: " + what)

    result = native_call(
        lib.register_scan, skin, offsets, indices, names, points,
        np.ascontiguousarray(in_template, np.float32), np.asarray(face_offsets, np.int32),
        np.asarray(face_indices, np.int32), None, names, points, options,
        shape_prior_mean=np.ascontiguousarray(skin, np.float32),
        shape_prior_modes=np.ascontiguousarray(pack.identity_modes[:PRIOR_MODES, :pack.skin_vertex_count]),
        progress=registration_progress)
    fitted_template = np.asarray(result["vertices"], np.float64)
    bend = _prior_bend(pack, fitted_template, np.asarray(result["shape_prior_weights"])) * MM_PER_UNIT[pack.units]
    fitted = s * fitted_template @ r.T + t
    report = result["report"]
    face = slice(*pack.regions["face"])
    _, mirror_rotation, mirror_centre = similarity_fit(skin[face], fitted[face])
    return AutoLandmarks(landmarks=pack.landmarks(fitted), scale=float(s), rotation=r, translation=t,
                         alignment_mm=residual * MM_PER_UNIT[pack.units], bend_mm=bend,
                         unmatched_fraction=float(report["unmatched_fraction"]), fitted=fitted.astype(np.float32),
                         mirror_centre=mirror_centre, mirror_normal=mirror_rotation[:, 0])


def _prior_bend(pack, fitted, weights):
    """How far the ICP had to bend the prior's face (90th percentile, template units, pose
    removed): a person's own details stay near a millimetre, a mesh that is no face (or a fit on
    the wrong part of it) needs centimetres."""
    modes = pack.identity_modes[:len(weights), :pack.skin_vertex_count]
    prior_shape = pack.vertices[:pack.skin_vertex_count] + np.tensordot(weights, modes, 1)
    face = slice(*pack.regions["face"])
    s, r, t = similarity_fit(prior_shape[face], fitted[face])
    bend = np.linalg.norm(fitted[face] - (s * prior_shape[face] @ r.T + t), axis=1)
    return float(np.quantile(bend, BEND_QUANTILE))
