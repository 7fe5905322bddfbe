"""Render Clip and Render Contact Sheet as background jobs (jobs/render_job.py,
hyojo.api.BackgroundRender, the operators): the movie or sheet is rendered by a separate Blender
from a copy of the scene, so every setting of the artist's scene (the stamp settings a sheet's
labels use included) is the same before and after; the chosen frames are rendered; Cancel stops it
and leaves no file; the camera and lights are made once, in their own collection."""
import os
import time

import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import scene_settings as settings  # noqa: E402
from hyojo.core.errors import HyojoError  # noqa: E402


@pytest.fixture
def face(keyed_face):
    import hyojo.api as api
    scene = bpy.context.scene
    bpy.context.view_layer.objects.active = keyed_face
    api.animate_text(keyed_face, "あい", start_frame=1)
    scene.frame_start, scene.frame_end = 1, 3
    scene.render.resolution_x, scene.render.resolution_y = 320, 200   # the artist's own, not the panel's
    s = scene.hyojo_render
    s.engine, s.resolution_x, s.resolution_y, s.samples = "WORKBENCH", 64, 48, 1
    return keyed_face


def test_render_clip_leaves_the_scene_as_it_was(face, tmp_path):
    scene = bpy.context.scene
    s = scene.hyojo_render
    s.movie_path, s.clip_range = str(tmp_path / "clip.mp4"), "SCENE"
    before = settings(scene, face)
    assert bpy.ops.hyojo.render_clip() == {"FINISHED"}
    assert (tmp_path / "clip.mp4").stat().st_size > 1000
    assert settings(scene, face) == before
    assert os.listdir(tmp_path) == ["clip.mp4"]


def test_a_cancelled_contact_sheet_leaves_no_file(face, tmp_path):
    import hyojo.api as api
    scene = bpy.context.scene
    before = settings(scene, face)
    sheet = api.start_render_contact_sheet(scene, face, str(tmp_path / "sheet.png"))
    assert sheet.poll() is None   # rendering in its own Blender
    sheet.cancel()
    assert sheet.poll() is not None and os.listdir(tmp_path) == [] and not os.path.exists(sheet.folder)
    assert settings(scene, face) == before


def test_chosen_frames_and_cancel(face, tmp_path):
    import hyojo.api as api
    scene = bpy.context.scene
    before = settings(scene, face)
    frames = api.clip_frames(scene, face, "CHOSEN", (1, 400))
    assert frames == (1, 400) and api.clip_frames(scene, face, "SCENE") == (1, 3)
    with pytest.raises(HyojoError, match="before its first"):
        api.clip_frames(scene, face, "CHOSEN", (5, 2))
    clip = api.start_render_clip(scene, face, str(tmp_path / "long.mp4"), frames,
                                 setup=dict(engine="WORKBENCH", resolution=(64, 48), samples=1))
    deadline = time.monotonic() + 50
    while clip.job.done < 2 and clip.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    assert clip.poll() is None and clip.job.total == 400 and clip.job.done >= 2, clip.job.errors
    clip.cancel()
    assert clip.poll() is not None
    assert os.listdir(tmp_path) == [] and not os.path.exists(clip.folder)
    assert settings(scene, face) == before


def test_the_rig_is_made_once_in_its_own_collection(face):
    import hyojo.api as api
    scene = bpy.context.scene
    api.setup_render(scene, face, engine="WORKBENCH", resolution=(64, 48), samples=1)
    api.setup_render(scene, face, engine="WORKBENCH", resolution=(64, 48), samples=1, view="three_quarter")
    rig = bpy.data.collections["Hyojo rig"]
    assert sorted(o.name for o in rig.objects) == ["Hyojo camera", "Hyojo fill", "Hyojo key", "Hyojo rim"]
    assert all(o.users_collection == (rig,) for o in rig.objects)
    assert not [o for o in bpy.data.objects if o.name.startswith("Hyojo camera.")]
