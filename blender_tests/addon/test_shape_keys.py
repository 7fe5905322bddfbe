"""The add-on inside Blender: expression keys on the artist's mesh, presets, undo, live sliders."""
import json
import os
import subprocess

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")
import bmesh  # noqa: E402

from hyojo.blender import mesh_arrays, shape_keys  # noqa: E402
from hyojo.core.model.database import read_landmarks_json  # noqa: E402
from hyojo.core.meshio import read_mesh  # noqa: E402
from hyojo.core.naming import PRESETS  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HELD_OUT = "s011"


@pytest.fixture(scope="module")
def addon():
    import hyojo
    hyojo.register()
    yield hyojo
    hyojo.unregister()


@pytest.fixture(scope="module")
def model_path(tmp_path_factory, mesh_db):
    from hyojo.core.model.model import build_model
    path = str(tmp_path_factory.mktemp("model") / "face.hyojo")
    build_model(mesh_db.without([HELD_OUT])).save(path)
    return path


@pytest.fixture
def scene(addon, model_path):
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.context.scene.hyojo.model_path = model_path
    return bpy.context.scene


def face_object(mesh_db, name="face", remesh=False):
    mesh = mesh_db.topology
    vertices = mesh_db.expression_mesh(HELD_OUT, "neutral")
    data = mesh_arrays.new_mesh(name, vertices, mesh.face_offsets, mesh.face_indices)
    if remesh:
        bm = bmesh.new()
        bm.from_mesh(data)
        bmesh.ops.subdivide_edges(bm, edges=bm.edges[:], cuts=1, use_grid_fill=True)
        bmesh.ops.triangulate(bm, faces=bm.faces[:])
        bm.to_mesh(data)
        bm.free()
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def key_positions(obj, name):
    block = obj.data.shape_keys.key_blocks[name]
    co = np.empty(3 * len(block.data), np.float32)
    block.data.foreach_get("co", co)
    return co.reshape(-1, 3)


def test_keys_match_the_command_line_for_the_template_topology(scene, mesh_db, mesh_db_dir, model_path, tmp_path):
    import hyojo.api as api
    obj = face_object(mesh_db)
    names = api.add_expression_shape_keys(obj, api.load_model(model_path))
    assert names == list(PRESETS["hyojo"].values())
    for expression in ("a", "smile_open"):
        out = tmp_path / ("%s.obj" % expression)
        subprocess.run([os.path.join(REPO, "bin", "hyojo"), "generate", "--model", model_path, "--face",
                        os.path.join(mesh_db_dir, HELD_OUT, "neutral.obj"), "--expression", expression,
                        "--out", str(out)], check=True, capture_output=True)
        np.testing.assert_allclose(key_positions(obj, expression), read_mesh(out).vertices, atol=2e-4)


@pytest.mark.parametrize("preset", ["hyojo", "vrm", "mmd"])
def test_naming_presets(scene, mesh_db, preset):
    obj = face_object(mesh_db)
    obj.hyojo.naming = preset
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    assert names == ["Basis"] + list(PRESETS[preset].values())


def test_second_apply_replaces_only_hyojo_keys(scene, mesh_db):
    # Undo needs a window: blender_tests/addon/test_ui_session.py checks it under Xvfb.
    obj = face_object(mesh_db)
    obj.shape_key_add(name="Basis")
    mine = obj.shape_key_add(name="my_blink")
    mine.data[0].co = (1.0, 2.0, 3.0)
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    assert names.count("a") == 1 and len(names) == 2 + 7 and "my_blink" in names
    assert tuple(obj.data.shape_keys.key_blocks["my_blink"].data[0].co) == (1.0, 2.0, 3.0)
    assert bpy.ops.hyojo.remove_expression_keys() == {"FINISHED"}
    assert [k.name for k in obj.data.shape_keys.key_blocks] == ["Basis", "my_blink"]


def test_strength_slider_updates_the_key(scene, mesh_db):
    obj = face_object(mesh_db)
    bpy.ops.hyojo.add_expression_keys()
    basis = shape_keys.basis_positions(obj)
    before = key_positions(obj, "a") - basis
    obj.hyojo.strength_a = 2.0
    after = key_positions(obj, "a") - basis
    assert np.abs(after - before).max() > 1e-3
    obj.hyojo.strength_a = 1.0
    np.testing.assert_allclose(key_positions(obj, "a") - basis, before, atol=1e-5)


def test_face_anywhere_and_remeshed(scene, mesh_db, mesh_db_dir, model_path):
    """A remeshed copy (different topology) rotated, scaled and moved in the scene, registered
    from landmark empties, gets keys within 1 mm of the template-topology result."""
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
    for mean, p99 in errors.values():
        assert mean < 0.3 and p99 < 1.0, errors


def test_import_database_and_save_moved_landmarks(scene, mesh_db_dir, tmp_path):
    import shutil
    db = tmp_path / "db"
    shutil.copytree(mesh_db_dir, db)
    scene.hyojo.database_dir = str(db)
    assert bpy.ops.hyojo.import_database(subject="s002") == {"FINISHED"}
    obj = bpy.data.objects["s002_a"]
    assert len(obj.data.vertices) == 13294 and obj.users_collection[0].name == "s002"
    empties = {c["hyojo_landmark"]: c for c in obj.children if "hyojo_landmark" in c}
    assert {"pupil_left", "glabella", "lm30"} <= set(empties)
    empties["lm30"].location.z += 0.5
    bpy.context.view_layer.objects.active = obj
    bpy.context.view_layer.update()
    assert bpy.ops.hyojo.save_landmarks() == {"FINISHED"}
    saved, units = read_landmarks_json(str(db / "s002" / "a.landmarks.json"))
    original, _ = read_landmarks_json(os.path.join(mesh_db_dir, "s002", "a.landmarks.json"))
    assert units == "cm"
    assert abs(saved["lm30"][2] - original["lm30"][2] - 0.5) < 1e-4
    assert abs(saved["glabella"][0] - original["glabella"][0]) < 1e-4


def test_model_reloads_when_the_blend_opens(scene, mesh_db, tmp_path, model_path):
    bpy.ops.hyojo.load_model(filepath=model_path)
    assert scene.hyojo.model_loaded and scene.hyojo.model_subjects == 11
    path = str(tmp_path / "scene.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    assert bpy.context.scene.hyojo.model_loaded and bpy.context.scene.hyojo.model_subjects == 11


def test_scan_database_is_registered_and_marked(scene, scan_db_dir, tmp_path):
    """A raw-scan database: Build Model registers every scan onto the manifest's template first
    and marks each as registered (R) or failed (F) in the database table."""
    import shutil
    db = tmp_path / "scans"
    shutil.copytree(scan_db_dir, db)
    import json as _json
    manifest = _json.loads((db / "manifest.json").read_text())
    # Two more subjects (copies of the same person's scans) so that a model can be built.
    for sid in ("s001", "s002"):
        shutil.copytree(db / "s000", db / sid)
        manifest["subjects"].append(_json.loads(_json.dumps(manifest["subjects"][0]).replace("s000", sid)))
    (db / "manifest.json").write_text(_json.dumps(manifest))
    os.remove(db / "s000" / "o.landmarks.json")  # this scan must fail
    s = scene.hyojo
    s.database_dir = str(db)
    s.model_path = str(tmp_path / "scan.hyojo")
    s.skip_failed = True
    assert bpy.ops.hyojo.scan_database() == {"FINISHED"}
    assert bpy.ops.hyojo.build_model() == {"FINISHED"}
    flags = {row.name: row.present for row in s.database_rows}
    assert flags["s000"] == "RRRRRFRR" and flags["s001"] == flags["s002"] == "RRRRRRRR", flags
    assert (tmp_path / "scan.hyojo").exists() and s.model_subjects == 3


@pytest.mark.parametrize("field, arrays", [
    ("shape_prior", {"neutral": (10, 3), "identity_modes": (2, 10, 3)}),
    ("blendshapes", {"expression_deltas": (4, 10, 3)}),
])
def test_bad_prior_file_is_named_and_nothing_is_written(scene, scan_db_dir, tmp_path, field, arrays):
    """Build Model on a scan database with a shape prior or blendshapes of the wrong topology: the
    error names the file, no scan is marked and no model file appears."""
    bad = tmp_path / ("wrong_topology_%s.npz" % field)
    np.savez(bad, **{name: np.zeros(shape, np.float32) for name, shape in arrays.items()})
    s = scene.hyojo
    s.database_dir = scan_db_dir
    s.model_path = str(tmp_path / "prior.hyojo")
    s.shape_prior = s.blendshapes = ""
    setattr(s, field, str(bad))
    assert bpy.ops.hyojo.scan_database() == {"FINISHED"}
    before = [row.present for row in s.database_rows]
    with pytest.raises(RuntimeError, match=bad.name):
        bpy.ops.hyojo.build_model()
    assert [row.present for row in s.database_rows] == before and not (tmp_path / "prior.hyojo").exists()
