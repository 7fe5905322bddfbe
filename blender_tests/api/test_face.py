"""hyojo.api.face in Blender: expression keys through the face fit, on the template topology and
on a remeshed, moved copy fitted from landmark empties."""
import json
import os
import subprocess

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import HELD_OUT, face_object, key_positions  # noqa: E402
from hyojo.blender import shape_keys  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.model.database import read_landmarks_json  # noqa: E402
from hyojo.core.naming import PRESETS  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_keys_match_the_command_line_for_the_template_topology(scene, mesh_db, mesh_db_dir, model_path, tmp_path):
    import hyojo.api as api
    obj = face_object(mesh_db)
    names = api.add_expression_shape_keys(obj, api.load_model(model_path))
    assert names == list(PRESETS["hyojo"].values()) + ["hyojo_blink"]   # the face pack's blink too
    for expression in ("a", "smile_open"):
        out = tmp_path / ("%s.obj" % expression)
        subprocess.run([os.path.join(REPO, "bin", "hyojo"), "generate", "--model", model_path, "--face",
                        os.path.join(mesh_db_dir, HELD_OUT, "neutral.obj"), "--expression", expression,
                        "--out", str(out)], check=True, capture_output=True)
        np.testing.assert_allclose(key_positions(obj, expression), read_mesh(out).vertices, atol=2e-4)


def test_face_anywhere_and_remeshed(scene, mesh_db, mesh_db_dir, model_path):
    """A remeshed copy (different topology) rotated, scaled and moved in the scene, registered
    from landmark empties, gets keys within 0.35 mm (mean) of the template-topology result."""
    import hyojo.api as api
    model = api.load_model(model_path)
    reference = face_object(mesh_db, "reference")
    api.add_expression_shape_keys(reference, model)
    ref_basis = shape_keys.basis_positions(reference)

    obj = face_object(mesh_db, "remeshed", remesh=True)
    obj.location = (3.0, -2.0, 1.0)
    obj.rotation_euler = (1.5708, 0.0, 0.4)
    obj.scale = (0.01, 0.01, 0.01)
    bpy.context.view_layer.update()
    landmarks, _ = read_landmarks_json(os.path.join(mesh_db_dir, HELD_OUT, "neutral.landmarks.json"))
    from mathutils import Vector
    for name, p in landmarks.items():
        empty = bpy.data.objects.new("hyojo_lm:" + name, None)
        bpy.context.scene.collection.objects.link(empty)
        empty.location = obj.matrix_world @ Vector(p)
        empty.parent = obj
        empty.matrix_parent_inverse = obj.matrix_world.inverted()
    bpy.context.view_layer.update()
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}

    # Expected: the template result interpolated at the remeshed vertices (midpoints of edges, centres).
    from hyojo import native
    basis = shape_keys.basis_positions(obj)
    bound = native.load().bind_to_surface(ref_basis, mesh_db.topology.face_offsets, mesh_db.topology.face_indices, basis)
    errors = {}
    for expression in ("a", "u", "smile_open"):
        expected = np.zeros_like(basis)
        native.load().apply_binding(bound["vertices"], bound["weights"], np.ones(len(basis), np.float32),
                                    key_positions(reference, expression) - ref_basis, expected)
        got = key_positions(obj, expression) - basis
        e = np.linalg.norm(got - expected, axis=1) * 10.0  # cm -> mm
        errors[expression] = (float(e.mean()), float(np.percentile(e, 99)))
    print("remeshed copy, mm (mean, p99):", json.dumps(errors))
    # The held-out person opens the jaw wide (jawOpen 0.86 in "a"): the worst 1% lie along the
    # parted lips, where a remeshed vertex between the lips is bound to one of them. The artist's
    # short ICP schedule (face_fit.FIT_SCHEDULE) gives 0.20-0.32 mm mean and 1.8-2.5 mm p99 here,
    # a scan registration's full one 0.18-0.29 and 1.6-2.2.
    for mean, p99 in errors.values():
        assert mean < 0.35 and p99 < 2.7, errors


def test_slider_writes_basis_plus_the_carried_displacement(scene, mesh_db, model_path):
    """The one-pass native key write gives what the fit's carry gives, on the template's topology
    and through a surface binding, for RBF and linear models alike."""
    import hyojo.api as api
    from hyojo.api import face as face_api
    from hyojo.core.fit.face_fit import FaceBinding
    from hyojo.core.model.model import build_model
    rbf = api.load_model(model_path)
    linear = build_model(mesh_db.without([HELD_OUT]), method="linear")
    template = face_object(mesh_db, "template")
    api.add_expression_shape_keys(template, rbf)
    bound = face_object(mesh_db, "bound", remesh=True)
    bound.shape_key_add(name="Basis")
    n = len(bound.data.vertices)
    rng = np.random.default_rng(0)
    weights = rng.random((n, 3)).astype(np.float32)
    weights /= weights.sum(axis=1, keepdims=True)
    fit = FaceBinding("surface", np.array([[0, 0, 2], [2, 0, 0], [0, 2, 0]], np.float32),
                      rng.integers(0, rbf.vertex_count, (n, 3)).astype(np.int32), weights,
                      rng.random(n).astype(np.float32))
    face_api._store_fit(bound, fit)
    for model in (rbf, linear):
        face_api.write_expression_keys(bound, model)
        for obj in (template, bound):
            assert api.update_expression_key(obj, model, "o", 1.7)
            expected = shape_keys.basis_positions(obj) + face_api.binding_of(obj).displacement(model, "o", 1.7)
            np.testing.assert_allclose(key_positions(obj, "o"), expected, atol=1e-4)


def test_slider_sees_the_basis_after_an_edit(scene, mesh_db, model_path):
    """The Basis is cached by the mesh's vertex positions: an edit that moves them (edit mode,
    sculpting) is seen by the next slider move; a script writing the Basis alone calls read_basis."""
    import hyojo.api as api
    from hyojo.api import face as face_api
    model = api.load_model(model_path)
    obj = face_object(mesh_db)
    api.add_expression_shape_keys(obj, model)
    d = face_api.binding_of(obj).displacement(model, "a", 1.5)
    moved = shape_keys.read_basis(obj) + np.float32(0.25)
    # As leaving edit mode does: the vertices and the Basis key both take the edit.
    obj.data.vertices.foreach_set("co", moved.ravel())
    obj.data.shape_keys.reference_key.data.foreach_set("co", moved.ravel())
    api.update_expression_key(obj, model, "a", 1.5)
    np.testing.assert_allclose(key_positions(obj, "a"), moved + d, atol=1e-4)
    # The Basis alone, by a script, then read afresh.
    script = moved - np.float32(0.5)
    obj.data.shape_keys.reference_key.data.foreach_set("co", script.ravel())
    shape_keys.read_basis(obj)
    api.update_expression_key(obj, model, "a", 1.5)
    np.testing.assert_allclose(key_positions(obj, "a"), script + d, atol=1e-4)


@pytest.mark.parametrize("basis_read,key_path", [("in place", "face space"), ("in place", "carried"),
                                                 ("cached", "face space")])
def test_the_slider_key_is_a_fresh_computation_after_edits(scene, mesh_db, mesh_db_dir, model_path, monkeypatch,
                                                           basis_read, key_path):
    """Every slider move's key is bit for bit what a computation from nothing gives (the Basis read
    afresh from Blender, fresh arrays, the model's rows carried afresh): after moves, after an edit
    in edit mode, and after a script writes the vertices. Read in place, a script writing the Basis
    key alone is seen too; the cached read (Blender versions whose keys are not one packed array)
    needs read_basis then. Both key paths (rows kept in the face's space for small K, or D carried
    every move) are checked."""
    import bmesh
    import hyojo.api as api
    from hyojo.api import face as face_api
    from hyojo.blender import key_views
    if basis_read == "cached":
        monkeypatch.setattr(key_views, "key_view", lambda block: None)
    monkeypatch.setattr(face_api, "FACE_SPACE_MODES", 10 ** 6 if key_path == "face space" else 0)
    model = api.load_model(model_path)
    obj = face_object(mesh_db, remesh=True)
    landmarks, _ = read_landmarks_json(os.path.join(mesh_db_dir, HELD_OUT, "neutral.landmarks.json"))
    api.add_expression_shape_keys(obj, model, landmarks=landmarks)

    def slider_matches_a_fresh_computation(strength):
        assert api.update_expression_key(obj, model, "a", strength)
        face_api._carried_rows.clear()
        fresh = face_api._key_positions(model, face_api.binding_of(obj), "a", strength, shape_keys.read_basis(obj))
        np.testing.assert_array_equal(key_positions(obj, "a"), fresh)
        return fresh

    for strength in (1.0, 2.0, 0.5, 2.0):
        before = slider_matches_a_fresh_computation(strength)
    # Edit mode on the Basis: every vertex 1 mm up, as an artist's grab would.
    obj.active_shape_key_index = 0
    bpy.ops.object.mode_set(mode="EDIT")
    bm = bmesh.from_edit_mesh(obj.data)
    bmesh.ops.translate(bm, vec=(0.0, 0.0, 1.0), verts=bm.verts[:])
    bmesh.update_edit_mesh(obj.data)
    bpy.ops.object.mode_set(mode="OBJECT")
    after = slider_matches_a_fresh_computation(2.0)
    np.testing.assert_allclose(after - before, np.broadcast_to([0.0, 0.0, 1.0], after.shape), atol=1e-4)
    # A script moving the vertices (the Basis key keeps its points): still the key's own Basis.
    vertices = np.empty(3 * len(obj.data.vertices), np.float32)
    obj.data.vertices.foreach_get("co", vertices)
    obj.data.vertices.foreach_set("co", vertices + np.float32(0.5))
    slider_matches_a_fresh_computation(1.5)
    # A script writing the Basis key alone.
    basis = shape_keys.read_basis(obj) if basis_read == "cached" else _key_basis(obj)
    obj.data.shape_keys.reference_key.data.foreach_set("co", (basis - np.float32(0.25)).ravel())
    if basis_read == "cached":
        shape_keys.read_basis(obj)
    slider_matches_a_fresh_computation(1.5)


def _key_basis(obj):
    co = np.empty(3 * len(obj.data.vertices), np.float32)
    obj.data.shape_keys.reference_key.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def test_both_key_paths_give_the_same_keys(scene, mesh_db, model_path, monkeypatch):
    """The rows kept in the face's space and the displacement carried every move are the same sum
    in another order: their keys agree to float rounding, on a bound face, for RBF and linear models."""
    import hyojo.api as api
    from hyojo.api import face as face_api
    from hyojo.core.fit.face_fit import FaceBinding
    from hyojo.core.model.model import build_model
    rbf = api.load_model(model_path)
    bound = face_object(mesh_db, "bound", remesh=True)
    bound.shape_key_add(name="Basis")
    n = len(bound.data.vertices)
    rng = np.random.default_rng(1)
    weights = rng.random((n, 3)).astype(np.float32)
    fit = FaceBinding("surface", np.array([[0, 0, 2], [2, 0, 0], [0, 2, 0]], np.float32),
                      rng.integers(0, rbf.vertex_count, (n, 3)).astype(np.int32),
                      weights / weights.sum(axis=1, keepdims=True), rng.random(n).astype(np.float32))
    basis = shape_keys.basis_positions(bound)
    for model in (rbf, build_model(mesh_db.without([HELD_OUT]), method="linear")):
        keys = {}
        for modes in (10 ** 6, 0):
            monkeypatch.setattr(face_api, "FACE_SPACE_MODES", modes)
            keys[modes] = [face_api._key_positions(model, fit, e, q, basis)
                           for e, q in (("a", 1.7), ("smile_open", -0.5))]
        for rows, carried in zip(keys[10 ** 6], keys[0]):
            np.testing.assert_allclose(rows, carried, atol=2e-5)
