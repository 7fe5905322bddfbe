"""The Export glTF operator: the active face and its speech to the Render section's glTF path, and
a clear refusal (nothing written) for a mesh without Hyojo's keys."""
import json
import struct

import pytest

bpy = pytest.importorskip("bpy")


def target_names(path):
    with open(path, "rb") as f:
        data = f.read()
    length, = struct.unpack_from("<I", data, 12)
    return json.loads(data[20:20 + length])["meshes"][0]["extras"]["targetNames"]


def test_export_gltf_writes_the_active_face(keyed_face, tmp_path):
    import hyojo.api as api
    bpy.context.view_layer.objects.active = keyed_face
    api.animate_text(keyed_face, "えお", start_frame=5000)
    bpy.context.scene.hyojo_render.gltf_path = str(tmp_path / "face.glb")
    assert bpy.ops.hyojo.export_gltf() == {"FINISHED"}
    assert target_names(tmp_path / "face.glb") == ["a", "i", "u", "e", "o", "smile_closed", "smile_open",
                                                         "hyojo_blink"]


def test_export_gltf_refuses_a_mesh_without_keys(addon, tmp_path):
    bare = bpy.data.objects.new("bare", bpy.data.meshes.new("bare"))
    bpy.context.scene.collection.objects.link(bare)
    bpy.context.view_layer.objects.active = bare
    bpy.context.scene.hyojo_render.gltf_path = str(tmp_path / "bare.glb")
    with pytest.raises(RuntimeError, match="bare has no Hyojo expression keys"):  # an ERROR report, headless
        bpy.ops.hyojo.export_gltf()
    assert "Generate Expression Keys" in bpy.context.window_manager.hyojo_last_error
    assert not (tmp_path / "bare.glb").exists()
