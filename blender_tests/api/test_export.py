"""hyojo.api.export_gltf in real Blender, through Blender's own glTF exporter: a face of the sample
database with its keys under each naming preset and two utterances on the timeline; the file
passes the Khronos glTF Validator with 0 errors, its targetNames are the preset's, and the morph
weights it animates equal the F-curves of the NLA strips at every sampled frame."""
import json
import os
import struct
import subprocess

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

from hyojo.core.expressions import LEARNT_EXPRESSIONS  # noqa: E402
from hyojo.core.naming import blink_key_name, key_names  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VALIDATOR = os.path.join(REPO, "bin", "validate-gltf")


@pytest.fixture(scope="module")
def sample(addon, tmp_path_factory):
    """(model, new face path) from the built-in sample database: runs without ../shared."""
    from hyojo import api
    from hyojo.core.sample.sample_database import write_sample_database
    db = str(tmp_path_factory.mktemp("sample") / "db")
    write_sample_database(db, subjects=4, extra_faces=1)
    return api.build_model(db), os.path.join(db, "new_faces", "s004.obj")


def spoken_face(sample, naming):
    from hyojo import api
    from hyojo.blender import mesh_arrays
    from hyojo.core.meshio import read_mesh
    model, face = sample
    bpy.ops.wm.read_homefile(use_empty=True)
    mesh = read_mesh(face)
    obj = bpy.data.objects.new("face", mesh_arrays.new_mesh("face", mesh.vertices, mesh.face_offsets,
                                                            mesh.face_indices))
    bpy.context.scene.collection.objects.link(obj)
    api.add_expression_shape_keys(obj, model, naming=naming)
    api.animate_text(obj, "あいうえお", start_frame=1)
    api.animate_text(obj, "わらう", start_frame=60, smile=0.5)
    return obj


def read_glb(path):
    """(glTF JSON, accessor index -> numpy array) of a binary glTF file."""
    with open(path, "rb") as f:
        data = f.read()
    magic, _version, length = struct.unpack_from("<4sII", data)
    assert magic == b"glTF" and length == len(data)
    json_length, = struct.unpack_from("<I", data, 12)
    doc = json.loads(data[20:20 + json_length])
    binary = data[20 + json_length + 8:]

    def accessor(i):
        a = doc["accessors"][i]
        view = doc["bufferViews"][a["bufferView"]]
        assert a["componentType"] == 5126  # float
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]]
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        return np.frombuffer(binary, np.float32, a["count"] * width, start).reshape(a["count"], width)
    return doc, accessor


def strip_weights(obj, names, frames):
    """What the NLA strips' F-curves say each key weighs at `frames` (0 outside every strip)."""
    from hyojo.blender.speech_keys import action_fcurves, utterance_strips
    weights = np.zeros((len(frames), len(names)))
    for _track, strip in utterance_strips(obj.data.shape_keys):
        curves = {fc.data_path.split('"')[1]: fc for fc in action_fcurves(strip.action)}
        for i, frame in enumerate(frames):
            if strip.frame_start <= frame <= strip.frame_end:
                local = frame - strip.frame_start + strip.action_frame_start
                weights[i] = [curves[n].evaluate(local) if n in curves else 0.0 for n in names]
    return weights


def validate(path):
    r = subprocess.run([VALIDATOR, path], capture_output=True, text=True)
    if r.returncode == 2 and "not installed" in r.stderr:
        pytest.skip("gltf-validator is not installed (make deps installs it)")
    return json.loads(r.stdout)


@pytest.mark.parametrize("naming", ["hyojo", "vrm", "mmd"])
def test_exported_clip_validates_and_replays_the_speech(sample, naming, tmp_path):
    from hyojo import api
    obj = spoken_face(sample, naming)
    scene = bpy.context.scene
    nla_before = [(t.name, t.mute, [s.name for s in t.strips]) for t in obj.data.shape_keys.animation_data.nla_tracks]
    actions_before = sorted(a.name for a in bpy.data.actions)
    result = api.export_gltf(scene, obj, str(tmp_path / "face.glb"))

    report = validate(result["path"])
    assert report["issues"]["numErrors"] == 0, report["issues"]["messages"]

    doc, accessor = read_glb(result["path"])
    preset = [key_names(naming)[e] for e in LEARNT_EXPRESSIONS] + [blink_key_name(naming)]
    assert doc["meshes"][0]["extras"]["targetNames"] == preset == result["targets"]
    channel = next(c for a in doc["animations"] for c in a["channels"] if c["target"]["path"] == "weights")
    sampler = next(a for a in doc["animations"] if channel in a["channels"])["samplers"][channel["sampler"]]
    times = accessor(sampler["input"]).ravel()
    weights = accessor(sampler["output"]).reshape(len(times), len(preset))
    frames = np.round(times * scene.render.fps).astype(int)
    assert np.allclose(times * scene.render.fps, frames, atol=1e-3)  # one sample per frame
    assert frames[0] <= 1 and frames[-1] >= result["frames"][1] - 1 and len(frames) > 60
    expected = strip_weights(obj, preset, frames)
    assert np.abs(weights - expected).max() < 1e-3
    assert weights.max() > 0.9, "the speech must reach its targets"

    # The artist's scene is as it was: the NLA, the actions, the selection.
    assert [(t.name, t.mute, [s.name for s in t.strips])
            for t in obj.data.shape_keys.animation_data.nla_tracks] == nla_before
    assert obj.data.shape_keys.animation_data.use_nla and obj.data.shape_keys.animation_data.action is None
    assert sorted(a.name for a in bpy.data.actions) == actions_before


def test_export_refuses_a_face_without_keys_and_a_wrong_suffix(sample, tmp_path):
    from hyojo import api
    from hyojo.core.errors import HyojoError
    obj = spoken_face(sample, "hyojo")
    with pytest.raises(HyojoError, match=r"\.glb"):
        api.export_gltf(bpy.context.scene, obj, str(tmp_path / "face.gltf"))
    bare = bpy.data.objects.new("bare", bpy.data.meshes.new("bare"))
    bpy.context.scene.collection.objects.link(bare)
    with pytest.raises(HyojoError, match="bare has no Hyojo expression keys"):
        api.export_gltf(bpy.context.scene, bare, str(tmp_path / "bare.glb"))
    assert not os.listdir(tmp_path)


def test_cli_exports_a_saved_clip(sample, tmp_path):
    obj = spoken_face(sample, "vrm")
    blend = str(tmp_path / "clip.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, copy=True)
    out = str(tmp_path / "face.glb")
    r = subprocess.run([os.path.join(REPO, "bin", "hyojo"), "export", "--blend", blend, "--out", out],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["targets"] == [key_names("vrm")[e] for e in LEARNT_EXPRESSIONS] + ["blink"]
    assert summary["path"] == out
    assert validate(out)["issues"]["numErrors"] == 0
    assert obj.name == "face"
    r = subprocess.run([os.path.join(REPO, "bin", "hyojo"), "export", "--blend", blend, "--out", out,
                        "--object", "nobody"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 1 and "no object named nobody" in r.stderr


def test_animate_export_writes_the_clip_as_gltf(sample, tmp_path):
    model, face = sample
    model_path = str(tmp_path / "face.hyojo")
    model.save(model_path)
    out = str(tmp_path / "said.glb")
    r = subprocess.run([os.path.join(REPO, "bin", "hyojo"), "animate", "--model", model_path, "--face", face,
                        "--text", "あおい", "--naming", "mmd", "--export", out], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    assert validate(out)["issues"]["numErrors"] == 0
    doc, _accessor = read_glb(out)
    assert doc["meshes"][0]["extras"]["targetNames"] == [key_names("mmd")[e] for e in LEARNT_EXPRESSIONS] + ["まばたき"]
    assert any(c["target"]["path"] == "weights" for a in doc["animations"] for c in a["channels"])


def test_export_enables_a_disabled_gltf_exporter(sample, tmp_path):
    import addon_utils
    from hyojo import api
    obj = spoken_face(sample, "hyojo")
    addon_utils.disable("io_scene_gltf2")
    try:
        api.export_gltf(bpy.context.scene, obj, str(tmp_path / "face.glb"))
    finally:
        enabled = addon_utils.check("io_scene_gltf2")[1]
        addon_utils.enable("io_scene_gltf2", default_set=False)
    assert enabled and (tmp_path / "face.glb").stat().st_size > 1000
