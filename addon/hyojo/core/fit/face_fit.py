"""Putting a model's displacements onto a particular face, wherever it sits and whatever its mesh.

A *face binding* maps the model's displacement field (model frame, template vertices) to the
face's own vertices, in the face's own coordinates:

* same topology as the template: a similarity fit (rotation, scale, translation) of the model's
  template to the face gives the frame; displacements are rotated and scaled into it;
* any other mesh: the template is registered onto the face from landmarks (the paper's
  normalisation, a thin-plate warp, non-rigid ICP), every face vertex is tied to the closest point
  of the fitted template, and the displacement there is interpolated, fading to zero for vertices
  far from the fitted face (hair, neck, accessories).
"""
from dataclasses import dataclass
from typing import Dict, Optional, Sequence

import numpy as np

from ... import native
from ..errors import HyojoError, native_call

# Vertices closer to the fitted template than FALLOFF_START * inter-pupil distance follow it fully,
# those beyond FALLOFF_END do not move; smoothstep in between.
FALLOFF_START = 0.04
FALLOFF_END = 0.12
FRAME_LANDMARKS = ("pupil_right", "pupil_left", "glabella", "subnasale")
# A fitted rotation this close to an axis permutation is taken as that permutation: landmark noise
# tilts a fit by a degree or so, while an artist's deliberate tilt is larger.
SNAP_DEGREES = 2.0
# The artist waits for this fit, so it runs half the stages of a scan's registration (three
# stiffness stages, against six): each stage is a sparse factorisation. On the face the keys move
# by 0.05 mm on average (docs/benchmarks.md); the jaw's underside and the back of the head, which
# expressions hardly move, are followed less closely. An empty dict gives the registration's own schedule.
FIT_SCHEDULE = {"stiffness": [50.0, 5.0, 1.0], "landmark_weight": [10.0, 2.0, 1.0],
                "max_distance_mm": [10.0, 6.0, 4.0]}


@dataclass
class FaceBinding:
    kind: str                             # "template" or "surface"
    frame: np.ndarray                     # (3, 3): model-frame displacement -> face coordinates
    vertices: Optional[np.ndarray] = None  # surface: (N, 3) template vertices per face vertex
    weights: Optional[np.ndarray] = None   # surface: (N, 3) barycentric weights
    falloff: Optional[np.ndarray] = None   # surface: (N,) 0..1
    report: Optional[dict] = None          # surface: the registration report

    def displacement(self, model, expression, strength=1.0):
        """(N, 3) displacement of the face's vertices, in the face's coordinates."""
        return self.carry(model.displacement(expression, strength))

    def carry(self, template_displacement):
        """Moves a (V, 3) model-frame displacement onto the face's vertices."""
        d = np.asarray(template_displacement, np.float32) @ self.frame.T.astype(np.float32)
        if self.kind == "template":
            return d
        out = np.empty((len(self.falloff), 3), np.float32)
        native_call(native.load().apply_binding, self.vertices, self.weights, self.falloff, d, out)
        return out


def similarity_fit(source, target, weights=None):
    """Least-squares s, R, t with target ~ s R source + t (Umeyama 1991)."""
    source = np.asarray(source, np.float64)
    target = np.asarray(target, np.float64)
    w = np.ones(len(source)) if weights is None else np.asarray(weights, np.float64)
    w = w / w.sum()
    mu_s, mu_t = w @ source, w @ target
    a, b = source - mu_s, target - mu_t
    cov = (b * w[:, None]).T @ a
    u, sigma, vt = np.linalg.svd(cov)
    d = np.ones(3)
    d[2] = np.sign(np.linalg.det(u @ vt)) or 1.0
    r = u @ np.diag(d) @ vt
    var_s = (w * (a * a).sum(axis=1)).sum()
    s = (sigma * d).sum() / var_s if var_s > 0 else 1.0
    return s, r, mu_t - s * r @ mu_s


def vertex_normals(vertices, face_offsets, face_indices):
    """Area-weighted vertex normals (N, 3) float32 of a polygon mesh (polygons fanned into triangles)."""
    return native_call(native.load().vertex_normals, np.asarray(vertices, np.float32).reshape(-1, 3),
                       np.asarray(face_offsets, np.int32), np.asarray(face_indices, np.int32))


def snapped_frame(s, r):
    """The fitted scale and rotation, snapped to a unit change (a power of ten) and, when within
    SNAP_DEGREES, to an axis permutation (Y-up <-> Z-up): a person's own size or a fit's small error
    must not scale or tilt the expression."""
    scale = 10.0 ** np.round(np.log10(s))
    nearest = np.zeros((3, 3))
    nearest[np.arange(3), np.abs(r).argmax(axis=1)] = np.sign(r[np.arange(3), np.abs(r).argmax(axis=1)])
    if abs(np.linalg.det(nearest)) == 1:
        angle = np.degrees(np.arccos(np.clip((np.trace(nearest.T @ r) - 1) / 2, -1, 1)))
        if angle < SNAP_DEGREES:
            r = nearest
    return (scale * r).astype(np.float32)


def _landmark_array(landmarks, names, what):
    missing = [n for n in names if n not in landmarks]
    if missing:
        raise HyojoError("%s lacks the landmarks %s" % (what, ", ".join(missing)))
    return np.array([landmarks[n] for n in names], np.float32).reshape(-1, 3)


def inter_pupil_distance(landmarks, what="the face"):
    p = _landmark_array(landmarks, ("pupil_right", "pupil_left"), what)
    distance = float(np.linalg.norm(p[1] - p[0]))
    if not distance > 0:
        raise HyojoError("%s: the two pupils coincide; move one of the pupil landmarks" % what)
    return distance


def bind_face(model, vertices, face_offsets=None, face_indices=None, landmarks: Optional[Dict[str, Sequence[float]]] = None,
              progress=None, schedule=None):
    """Bind a face (its vertices in its own coordinates) to the model. Landmarks (name -> xyz in the
    same coordinates) are required unless the face has the template's topology. `schedule`: the
    non-rigid ICP's NicpOptions fields (default FIT_SCHEDULE)."""
    vertices = np.ascontiguousarray(vertices, np.float32).reshape(-1, 3)
    if len(vertices) == model.vertex_count and not landmarks:
        s, r, _ = similarity_fit(model.template_vertices, vertices)
        return FaceBinding("template", snapped_frame(s, r))
    if not landmarks:
        raise HyojoError("the face has %d vertices, not the template's %d: place landmarks (at least %s) "
                         "so that the template can be registered to it"
                         % (len(vertices), model.vertex_count, ", ".join(FRAME_LANDMARKS)))
    if face_offsets is None or len(face_offsets) < 2:
        raise HyojoError("the face has no polygons; a mesh is needed, not a point cloud")
    template_landmarks = model.landmarks
    if not template_landmarks:
        raise HyojoError("the model carries no template landmarks; rebuild it from a database with "
                         "template.landmarks.json")
    names = [n for n in template_landmarks if n in landmarks]
    _landmark_array(landmarks, FRAME_LANDMARKS, "the face")
    # Register in the model's units: scale the face so its pupils are as far apart as the template's.
    to_model = inter_pupil_distance(template_landmarks, "the model's template") / inter_pupil_distance(landmarks)
    face_points = _landmark_array(landmarks, names, "the face") * to_model
    lib = native.load()
    options = lib.RegistrationOptions(template_units="cm", scan_units="cm")
    options.nicp = lib.NicpOptions(**(FIT_SCHEDULE if schedule is None else schedule))
    result = native_call(
        lib.register_scan,
        model.template_vertices, model.faces[0], model.faces[1], names,
        _landmark_array(template_landmarks, names, "the model's template"),
        vertices * to_model, np.asarray(face_offsets, np.int32), np.asarray(face_indices, np.int32), None,
        names, face_points, options, progress=progress)
    fitted = result["vertices"] / to_model
    matched = np.asarray(result["matched"], bool)
    s, r, _ = similarity_fit(model.template_vertices[matched] if matched.any() else model.template_vertices,
                             fitted[matched] if matched.any() else fitted)
    normals = vertex_normals(vertices, face_offsets, face_indices)
    binding = native_call(native.load().bind_to_surface, fitted, model.faces[0], model.faces[1], vertices, normals)
    ipd = inter_pupil_distance(landmarks)
    x = np.clip((binding["distance"] / ipd - FALLOFF_START) / (FALLOFF_END - FALLOFF_START), 0.0, 1.0)
    falloff = (1.0 - x * x * (3.0 - 2.0 * x)).astype(np.float32)
    return FaceBinding("surface", snapped_frame(s, r), binding["vertices"], binding["weights"], falloff,
                       result["report"])
