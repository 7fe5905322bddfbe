"""The add-on's rows of the bad-input catalogue (docs/bad-input.md): an operator given a bad file
reports the reader's message and leaves the scene, the shape keys, the saved .blend and the files
on disk as they were. Built on the sample database, so it runs without ../shared."""
import hashlib
import os

import pytest

bpy = pytest.importorskip("bpy")

from test_bad_input import ROWS, Fixtures, _argv  # noqa: E402  (the catalogue's rows and files)


@pytest.fixture(scope="module")
def fx(tmp_path_factory, addon):
    return Fixtures(tmp_path_factory.mktemp("operator_fixtures"))


@pytest.fixture
def face(fx, tmp_path):
    """The sample's new face with Hyojo's expression keys, in a scene saved as a .blend."""
    import hyojo.api as api
    from hyojo.blender import mesh_arrays
    from hyojo.core.meshio import read_mesh
    bpy.ops.wm.read_homefile(use_empty=True)
    mesh = read_mesh(fx.face)
    data = mesh_arrays.new_mesh("face", mesh.vertices, mesh.face_offsets, mesh.face_indices)
    obj = bpy.data.objects.new("face", data)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.context.scene.hyojo.model_path = fx.model
    api.add_expression_shape_keys(obj, api.load_model(fx.model))
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "scene.blend"))
    return obj


def _state(obj, folder):
    """What a failed operator must not change: the keys and their values, actions, files and the .blend."""
    keys = obj.data.shape_keys
    files = {}
    for root, _, names in os.walk(folder):
        for name in names:
            with open(os.path.join(root, name), "rb") as f:
                files[os.path.relpath(os.path.join(root, name), folder)] = hashlib.sha256(f.read()).hexdigest()
    return {"keys": [(k.name, round(k.value, 6), k.mute) for k in keys.key_blocks],
            "key_actions": keys.animation_data.action.name if keys.animation_data and keys.animation_data.action else None,
            "actions": sorted(a.name for a in bpy.data.actions),
            "frames": (bpy.context.scene.frame_start, bpy.context.scene.frame_end),
            "model_path": bpy.context.scene.hyojo.model_path, "files": files}


def _row(name):
    return next(r for r in ROWS if r.input == name)


# (operator, how it is set up, the catalogue row whose file it is given)
SPEECH_ROWS = [("LAB", ".lab times NaN"), ("LAB", ".lab times 1e25"), ("LAB", ".lab times backwards"),
               ("VOICEVOX", "VOICEVOX vowel_length 1e308"), ("VOICEVOX", "VOICEVOX nested 100,000 deep"),
               ("VOICEVOX", "VOICEVOX speedScale 0")]


@pytest.mark.parametrize("source,row_name", SPEECH_ROWS, ids=[r for _, r in SPEECH_ROWS])
def test_animate_with_a_bad_timing_file_changes_nothing(face, fx, tmp_path, source, row_name):
    row = _row(row_name)
    path = _argv(row, fx, tmp_path)[-1]
    before = _state(face, tmp_path)
    s = bpy.context.scene.hyojo_speech
    s.source, s.timing_file, s.start_frame = source, path, 1
    with pytest.raises(RuntimeError, match=row.message.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        bpy.ops.hyojo.animate_speech()
    assert _state(face, tmp_path) == before


MODEL_ROWS = ["NaN in the PCA basis (valid checksum)", "a classifier label out of range", "a truncated model",
              "a record claiming 10^12 elements"]


@pytest.mark.parametrize("row_name", MODEL_ROWS)
def test_loading_a_bad_model_changes_nothing(face, fx, tmp_path, row_name):
    row = _row(row_name)
    path = _argv(row, fx, tmp_path)[-1]
    before = _state(face, tmp_path)
    with pytest.raises(RuntimeError, match=os.path.basename(path)):
        bpy.ops.hyojo.load_model(filepath=path)
    assert _state(face, tmp_path) == before
    assert bpy.context.window_manager.hyojo_last_error.startswith(path)


def test_expression_keys_from_a_bad_model_change_nothing(face, fx, tmp_path):
    """The scene's model file damaged after the keys were made: Add Expression Keys refuses it."""
    row = _row("NaN in the PCA basis (valid checksum)")
    path = _argv(row, fx, tmp_path)[-1]
    bpy.context.scene.hyojo.model_path = path
    before = _state(face, tmp_path)
    with pytest.raises(RuntimeError, match="pca/basis"):
        bpy.ops.hyojo.add_expression_keys()
    assert _state(face, tmp_path) == before
