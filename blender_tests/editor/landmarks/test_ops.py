"""The Landmarks operators in real Blender: Auto Place on an artist's own asset (remeshed, rotated,
moved, in metres) then Generate, with keys compared to those from the true landmarks; Add by Hand,
Snap to Surface, mirrored editing, and a failure that leaves the scene as it was."""
import os

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import artist_asset, face_object, true_landmarks  # noqa: E402

MM_PER_M = 1000.0
MEDIAN_MM = 3.0     # the issue's bounds: auto landmarks' median error ...
KEYS_P95_MM = 0.5   # ... and keys against keys from the true landmarks
MIRROR_PLANE_MM = 2.0   # how far a person's own face's middle may lie from its mirror plane


def test_auto_place_then_generate_on_an_artist_asset(scene, mesh_db, mesh_db_dir):
    from blender_scene import key_positions
    from hyojo import api
    from hyojo.blender.landmarks import landmarks_from_empties
    from hyojo.blender.mesh_arrays import polygons, vertex_positions
    from hyojo.core.fit.face_fit import bind_face
    from hyojo.core.fit.landmark_names import PLACED_LANDMARKS
    obj, pose = artist_asset(mesh_db)
    assert bpy.ops.hyojo.auto_landmarks() == {"FINISHED"}
    placed = landmarks_from_empties(obj)
    assert set(placed) == set(PLACED_LANDMARKS)
    truth = {n: pose(p) for n, p in true_landmarks(mesh_db_dir).items() if n in placed}
    errors = [MM_PER_M * np.linalg.norm(np.subtract(placed[n], truth[n])) for n in truth]
    assert np.median(errors) < MEDIAN_MM, errors
    assert api.landmark_warning(obj) is None
    # The face's middle landmarks lie on the mirror plane Auto Place found, and that plane is the
    # person's: the true ones are near it too.
    from hyojo.blender.landmarks import SYMMETRY_PROPERTY
    from hyojo.core.fit.landmark_names import MIDLINE
    plane = np.array(obj[SYMMETRY_PROPERTY], float)
    normal = plane[3:] / np.linalg.norm(plane[3:])
    off_plane = [MM_PER_M * abs((np.array(placed[n]) - plane[:3]) @ normal) for n in MIDLINE]
    truth_off_plane = [MM_PER_M * abs((np.array(truth[n]) - plane[:3]) @ normal) for n in MIDLINE]
    print("middle landmarks off the mirror plane, mm: auto %s, true %s"
          % (np.round(off_plane, 3).tolist(), np.round(truth_off_plane, 2).tolist()))
    assert max(off_plane) < 1e-3 and max(truth_off_plane) < MIRROR_PLANE_MM, truth_off_plane
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    # The same keys from the true landmarks, through the same fit.
    model = api.load_model(scene.hyojo.model_path)
    basis = key_positions(obj, "Basis")
    binding = bind_face(model, vertex_positions(obj.data), *polygons(obj.data), landmarks=truth)
    for expression in ("a", "o"):
        expected = binding.displacement(model, expression)
        got = key_positions(obj, expression) - basis
        moving = np.linalg.norm(expected, axis=1) * MM_PER_M > 0.1
        difference = MM_PER_M * np.linalg.norm(got - expected, axis=1)[moving]
        assert np.quantile(difference, 0.95) < KEYS_P95_MM, np.quantile(difference, [0.5, 0.95, 1.0])


def test_a_failed_auto_place_leaves_the_scene_as_it_was(scene):
    data = bpy.data.meshes.new("points")
    data.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)], [], [])
    obj = bpy.data.objects.new("points", data)
    scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    objects = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="points has no polygons"):
        bpy.ops.hyojo.auto_landmarks()
    assert len(bpy.data.objects) == objects and not obj.children


def face_with_true_landmarks(scene, mesh_db, mesh_db_dir):
    """The held-out face with its true landmarks as empties and its mirror plane (x = 0); returns
    (object, {name: empty}, truth)."""
    from hyojo.blender.landmarks import landmark_empties, set_landmarks, store_symmetry
    from hyojo.core.fit.landmark_names import PLACED_LANDMARKS
    obj = face_object(mesh_db)
    truth = true_landmarks(mesh_db_dir)
    set_landmarks(obj, {n: truth[n] for n in PLACED_LANDMARKS}, 0.1, [scene.collection])
    store_symmetry(obj, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0])   # the corpus frame: x is the person's left
    bpy.context.view_layer.update()
    return obj, landmark_empties(obj), truth


def test_moving_a_landmark_moves_its_twin_unless_mirror_is_off(scene, mesh_db, mesh_db_dir):
    from hyojo.blender.landmarks import landmarks_from_empties
    obj, empties, truth = face_with_true_landmarks(scene, mesh_db, mesh_db_dir)
    empties["lm48"].location = (-3.0, -4.0, 10.0)             # the right mouth corner, moved by hand
    bpy.context.view_layer.update()
    assert np.allclose(landmarks_from_empties(obj)["lm54"], (3.0, -4.0, 10.0), atol=1e-5)
    obj.hyojo_landmarks.mirror = False
    empties["lm36"].location = (-5.0, 3.0, 8.0)
    bpy.context.view_layer.update()
    assert np.allclose(landmarks_from_empties(obj)["lm45"], truth["lm45"], atol=1e-5)


def test_a_landmark_of_the_face_middle_stays_on_its_plane_unless_mirror_is_off(scene, mesh_db, mesh_db_dir):
    from hyojo.blender.landmarks import landmarks_from_empties
    obj, empties, truth = face_with_true_landmarks(scene, mesh_db, mesh_db_dir)
    empties["lm30"].location = (0.7, -1.0, 12.5)              # the nose tip, dragged sideways and forward
    bpy.context.view_layer.update()
    assert np.allclose(landmarks_from_empties(obj)["lm30"], (0.0, -1.0, 12.5), atol=1e-5)
    obj.hyojo_landmarks.mirror = False
    empties["lm08"].location = (0.4, -9.0, 9.0)
    bpy.context.view_layer.update()
    assert np.allclose(landmarks_from_empties(obj)["lm08"], (0.4, -9.0, 9.0), atol=1e-5)


def test_snap_to_surface_puts_every_landmark_on_the_mesh(scene, mesh_db):
    from hyojo.blender.landmarks import landmarks_from_empties
    from hyojo.blender.mesh_arrays import polygons, vertex_positions
    from hyojo.core.fit.landmark_names import EYE_CORNERS, PUPILS
    from hyojo.core.fit.landmark_snap import closest_points
    obj = face_object(mesh_db)
    assert bpy.ops.hyojo.add_landmarks() == {"FINISHED"}   # rough, off the surface
    mesh = vertex_positions(obj.data), *polygons(obj.data)
    before = landmarks_from_empties(obj)
    _, off = closest_points(*mesh, list(before.values()))
    assert off.max() > 0.1
    assert bpy.ops.hyojo.snap_landmarks() == {"FINISHED"}
    after = landmarks_from_empties(obj)
    _, distance = closest_points(*mesh, [after[n] for n in after])
    for name, d in zip(after, distance):
        if name in PUPILS:   # on the eye, or between its corners over an open socket
            a, b = (np.array(after[c]) for c in EYE_CORNERS[name])
            assert d < 1e-4 or np.allclose(after[name], 0.5 * (a + b), atol=1e-4)
        else:
            assert d < 1e-4, name


def test_add_landmarks_roughly_in_place_and_only_once(scene, mesh_db, mesh_db_dir):
    """Add by Hand puts the template's landmarks onto the mesh by its bounding box (close enough
    for the artist to refine), and a second click adds none twice."""
    import os

    import numpy as np
    from blender_scene import HELD_OUT
    from hyojo.blender.landmarks import landmarks_from_empties
    from hyojo.core.model.database import read_landmarks_json
    obj = face_object(mesh_db)
    assert bpy.ops.hyojo.add_landmarks() == {"FINISHED"}
    placed = landmarks_from_empties(obj)
    assert {"pupil_right", "pupil_left", "glabella", "subnasale", "lm30", "lm08"} <= set(placed)
    truth, _ = read_landmarks_json(os.path.join(mesh_db_dir, HELD_OUT, "neutral.landmarks.json"))
    vertices = np.array([v.co for v in obj.data.vertices])
    diagonal = np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0))
    errors = {n: float(np.linalg.norm(np.array(p) - truth[n])) / diagonal for n, p in placed.items()}
    assert max(errors.values()) < 0.1, errors
    children = len(obj.children)
    assert bpy.ops.hyojo.add_landmarks() == {"FINISHED"}
    assert len(obj.children) == children
