"""The Render operators: the preset set up on a face with speech, and a contact sheet of it,
rendered in a separate Blender so that the scene (its stamp settings included) is as it was."""
import os

import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import scene_settings  # noqa: E402


@pytest.fixture
def face(keyed_face):
    return keyed_face


def test_render_section_sets_up_and_renders_a_contact_sheet(face, tmp_path):
    import hyojo.api as api
    bpy.context.view_layer.objects.active = face
    api.animate_text(face, "あい", start_frame=4000)
    s = bpy.context.scene.hyojo_render
    s.engine, s.resolution_x, s.resolution_y, s.samples = "WORKBENCH", 96, 72, 1
    s.sheet_path = str(tmp_path / "sheet.png")
    assert bpy.ops.hyojo.setup_render() == {"FINISHED"}
    assert bpy.context.scene.camera.name == "Hyojo camera"
    assert {"Hyojo key", "Hyojo fill", "Hyojo rim"} <= {o.name for o in bpy.data.objects}
    assert face.data.materials[0].name == "Hyojo skin"
    before = scene_settings(bpy.context.scene, face)
    assert bpy.ops.hyojo.render_contact_sheet() == {"FINISHED"}
    assert (tmp_path / "sheet.png").stat().st_size > 1000
    assert scene_settings(bpy.context.scene, face) == before
    assert sorted(os.listdir(tmp_path)) == ["sheet.png"]


def test_the_contact_sheet_has_a_labelled_tile_per_mora_and_no_black_padding(face, tmp_path):
    import hyojo.api as api
    import numpy as np
    from hyojo.blender import speech_keys
    bpy.context.view_layer.objects.active = face
    speech_keys.remove_speech(face.data.shape_keys)
    api.animate_text(face, "アイウエオカ", start_frame=4000)   # 7 morae in all: 6 in a row, one on the next
    api.animate_text(face, "き", start_frame=4100)
    tiles = api.contact_sheet_tiles(face)
    assert [label for _, label in tiles] == ["アイウエオカ: %s" % k for k in "アイウエオカ"] + ["き: キ"]
    assert len({frame for frame, _ in tiles}) == len(tiles)
    s = bpy.context.scene.hyojo_render
    s.engine, s.resolution_x, s.resolution_y, s.samples = "WORKBENCH", 96, 72, 1
    s.sheet_path = str(tmp_path / "sheet.png")
    assert bpy.ops.hyojo.render_contact_sheet() == {"FINISHED"}
    image = bpy.data.images.load(s.sheet_path)
    w, h = image.size
    pixels = np.array(image.pixels[:], np.float32).reshape(h, w, 4)
    assert (w, h) == (6 * 96, 2 * 72)
    gap = pixels[:72, 96:]           # the bottom row past its one tile (Blender's rows start at the bottom)
    assert gap[..., 3].max() == 0.0, "empty cells are transparent, not black"
    assert pixels[72:, :, 3].min() == 1.0
