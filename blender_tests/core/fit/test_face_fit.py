"""hyojo.core.fit.face_fit without Blender: the similarity fit, the snapped frame, and binding a face of
the ICT corpus to a model, in the template's topology (posed elsewhere) and as a mesh of its own."""
import os

import numpy as np
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.fit.face_fit import FALLOFF_END, FIT_SCHEDULE, bind_face, inter_pupil_distance, similarity_fit, snapped_frame
from hyojo.core.model.model import build_model
from hyojo.core.scan.registration import read_landmarks

SUBJECT = "s011"                                          # held out of the model
Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # Y-up -> Z-up
MM_PER_CM = 10.0
HAT_LIFT_CM = 30.0   # far beyond FALLOFF_END inter-pupil distances from the face


def rotation(axis, degrees):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    a = np.radians(degrees)
    return np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * k @ k


@pytest.fixture(scope="module")
def model(mesh_db):
    return build_model(mesh_db.without([SUBJECT]), method="linear")


@pytest.fixture(scope="module")
def face(mesh_db, mesh_db_dir):
    """The held-out subject's neutral and its landmarks (name -> xyz), in the corpus's frame (cm)."""
    names, points, _ = read_landmarks(os.path.join(mesh_db_dir, SUBJECT, "neutral.landmarks.json"))
    return mesh_db.expression_mesh(SUBJECT, "neutral"), dict(zip(names, points.tolist()))


def with_hat(vertices, topology, polygons=200):
    """The face plus a detached copy of its first polygons, lifted HAT_LIFT_CM: a mesh of its own
    topology whose extra part is far from any face."""
    offsets, indices = topology.face_offsets, topology.face_indices
    corners = indices[:offsets[polygons]]
    used = np.unique(corners)
    renumber = np.full(len(vertices), -1, np.int64)
    renumber[used] = len(vertices) + np.arange(len(used))
    hat = vertices[used] + np.array([0.0, HAT_LIFT_CM, 0.0])
    return (np.concatenate([vertices, hat]).astype(np.float32),
            np.concatenate([offsets, offsets[-1] + offsets[1:polygons + 1]]).astype(np.int32),
            np.concatenate([indices, renumber[corners]]).astype(np.int32))


# ---- the similarity fit and its snapping --------------------------------------------------------

def test_similarity_fit_recovers_a_known_similarity():
    rng = np.random.default_rng(0)
    source = rng.normal(size=(60, 3))
    r = rotation([0.3, -1.0, 0.5], 37.0)
    target = 2.5 * source @ r.T + np.array([4.0, -1.0, 7.5])
    s, fitted, t = similarity_fit(source, target)
    assert s == pytest.approx(2.5) and np.allclose(fitted, r) and np.allclose(t, [4.0, -1.0, 7.5])
    # points with no weight do not pull the fit
    spoiled = target.copy()
    spoiled[:10] += rng.normal(scale=50.0, size=(10, 3))
    weights = np.r_[np.zeros(10), np.ones(50)]
    s, fitted, t = similarity_fit(source, spoiled, weights)
    assert s == pytest.approx(2.5) and np.allclose(fitted, r) and np.allclose(t, [4.0, -1.0, 7.5])
    # a mirrored target still gives a rotation, never a reflection
    _, mirrored, _ = similarity_fit(source, source * np.array([-1.0, 1.0, 1.0]))
    assert np.linalg.det(mirrored) == pytest.approx(1.0)


def test_the_frame_snaps_to_unit_changes_and_axis_swaps():
    frame = snapped_frame(9.3, Z_UP @ rotation([0, 0, 1], 1.5))  # a person's size, a fit's small error
    np.testing.assert_array_equal(frame, MM_PER_CM * Z_UP)
    tilted = rotation([0, 0, 1], 5.0)                            # a real tilt is kept
    np.testing.assert_allclose(snapped_frame(1.2, tilted), tilted, atol=1e-6)


def test_inter_pupil_distance():
    assert inter_pupil_distance({"pupil_right": [-3, 0, 0], "pupil_left": [3, 0, 0]}) == 6.0
    with pytest.raises(HyojoError, match="the face: the two pupils coincide; move one"):
        inter_pupil_distance({"pupil_right": [1, 2, 3], "pupil_left": [1, 2, 3]})
    with pytest.raises(HyojoError, match="the face lacks the landmarks pupil_left"):
        inter_pupil_distance({"pupil_right": [1, 2, 3]})


# ---- binding ------------------------------------------------------------------------------------

def test_a_face_in_the_template_topology_binds_by_its_frame(model, face):
    vertices, _ = face
    own = bind_face(model, vertices)
    assert own.kind == "template"
    np.testing.assert_array_equal(own.frame, np.eye(3))  # another person's size does not scale the expression
    posed = MM_PER_CM * vertices @ Z_UP.T + np.array([50.0, -30.0, 1000.0])   # Z-up, millimetres, elsewhere
    binding = bind_face(model, posed)
    assert binding.kind == "template"
    np.testing.assert_array_equal(binding.frame, MM_PER_CM * Z_UP)
    expected = MM_PER_CM * model.displacement("a", 1.5) @ Z_UP.T
    np.testing.assert_allclose(binding.displacement(model, "a", 1.5), expected, rtol=1e-5, atol=1e-4)


@pytest.fixture(scope="module")
def surface_binding(model, face, mesh_db):
    vertices, landmarks = face
    mesh = with_hat(vertices, mesh_db.topology)
    return mesh, bind_face(model, *mesh, landmarks=landmarks)


def test_a_mesh_of_its_own_is_registered_and_bound_by_closest_points(model, face, surface_binding):
    vertices, landmarks = face
    (bound_vertices, _, _), binding = surface_binding
    n = len(vertices)
    assert binding.kind == "surface" and len(binding.falloff) == len(bound_vertices)
    np.testing.assert_array_equal(binding.frame, np.eye(3))
    assert binding.report["mean_distance_mm"] < 1.0
    assert np.all((binding.falloff >= 0) & (binding.falloff <= 1))
    # Every vertex the expression clearly moves follows the fit fully (the short schedule may leave
    # the jaw's underside and the back of the head, which hardly move, farther from the fit).
    size = np.linalg.norm(bind_face(model, vertices).displacement(model, "a"), axis=1)
    moving = size > 0.1 * size.max()
    assert binding.falloff[:n][moving].mean() > 0.99 and not binding.falloff[n:].any()
    assert HAT_LIFT_CM > 2 * FALLOFF_END * inter_pupil_distance(landmarks)
    # The face is the template's topology under another name, so the carried displacement must be the
    # one the template binding gives, and the hat must not move.
    carried = binding.displacement(model, "a")
    direct = bind_face(model, vertices).displacement(model, "a")
    size = np.linalg.norm(direct, axis=1)
    moving = size > 0.1 * size.max()
    error = np.linalg.norm(carried[:n] - direct, axis=1)
    assert error[moving].mean() < 0.1 * size[moving].mean(), (error[moving].mean(), size[moving].mean())
    assert not carried[n:].any()


def test_the_artists_short_schedule_gives_the_full_registrations_keys(model, face, surface_binding):
    """The fit the artist waits for (FIT_SCHEDULE) runs half the ICP's stages of a scan's
    registration; its keys must still be the full schedule's, away from the parted lips."""
    vertices, landmarks = face
    mesh, quick = surface_binding
    full = bind_face(model, *mesh, landmarks=landmarks, schedule={})
    assert len(FIT_SCHEDULE["stiffness"]) < len(full_schedule_stiffness())
    n = len(vertices)
    difference = np.linalg.norm(quick.displacement(model, "a")[:n] - full.displacement(model, "a")[:n], axis=1) * MM_PER_CM
    print("short vs full schedule, key a, mm: mean %.3f p99 %.3f max %.3f"
          % (difference.mean(), np.percentile(difference, 99), difference.max()))
    assert difference.mean() < 0.1 and np.percentile(difference, 99) < 0.5, difference.mean()


def full_schedule_stiffness():
    from hyojo import native
    return native.load().NicpOptions().stiffness


def test_binding_needs_landmarks_polygons_and_the_frame_points(model, face, mesh_db):
    vertices, landmarks = face
    mesh = with_hat(vertices, mesh_db.topology)
    with pytest.raises(HyojoError, match="not the template's 13294: place landmarks"):
        bind_face(model, *mesh)
    with pytest.raises(HyojoError, match="no polygons"):
        bind_face(model, mesh[0], landmarks=landmarks)
    partial = {k: v for k, v in landmarks.items() if k != "subnasale"}
    with pytest.raises(HyojoError, match="the face lacks the landmarks subnasale"):
        bind_face(model, *mesh, landmarks=partial)
