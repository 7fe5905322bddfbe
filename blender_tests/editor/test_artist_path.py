"""The whole artist path of issue 20 through the add-on's operators, on the artist's own asset (a
remeshed, rotated, metre-scale head far from the origin) without touching a landmark by hand:
Auto Place, Generate, a five-line script, Render Clip with its progress, and the scene's settings
the same before and after the render."""
import time

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import artist_asset, key_positions, scene_settings, true_landmarks  # noqa: E402

SCRIPT = "だいがく\nアメリカ\nイタリア\nウミガメ\nブラジル\n"
MM_PER_M = 1000.0


def test_auto_landmarks_keys_a_script_and_a_clip_on_an_artist_asset(scene, mesh_db, mesh_db_dir, tmp_path):
    import hyojo.api as api
    from hyojo.blender import speech_keys
    from hyojo.blender.landmarks import landmarks_from_empties
    obj, pose = artist_asset(mesh_db)
    assert bpy.ops.hyojo.auto_landmarks() == {"FINISHED"}
    placed = landmarks_from_empties(obj)
    truth = true_landmarks(mesh_db_dir)
    errors = [MM_PER_M * np.linalg.norm(np.subtract(p, pose(truth[n]))) for n, p in placed.items()]
    assert np.median(errors) < 3.0 and api.landmark_warning(obj) is None, errors

    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    # The open a moves the chin down by centimetres on this metre-scale mesh, not by metres or microns.
    jaw = MM_PER_M * np.linalg.norm(key_positions(obj, "a") - key_positions(obj, "Basis"), axis=1).max()
    assert 5.0 < jaw < 60.0, jaw

    script = tmp_path / "lines.txt"
    script.write_text(SCRIPT, encoding="utf-8")
    speech = scene.hyojo_speech
    speech.source, speech.timing_file = "SCRIPT", str(script)
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    spoken = speech_keys.spoken_utterances(obj.data.shape_keys)
    assert len(spoken) == 5
    starts = sorted(u["start_frame"] for u in spoken)
    assert all(b > a for a, b in zip(starts, starts[1:]))  # one after the other, not on top

    first, last = api.clip_frames(scene, obj, "SPEECH")
    assert last - first > 5 * 12  # five words of several morae each
    before = scene_settings(scene, obj)
    clip = api.start_render_clip(scene, obj, str(tmp_path / "clip.mp4"), (first, first + 11),
                                 setup=dict(engine="WORKBENCH", resolution=(64, 48), samples=1))
    seen = []
    deadline = time.monotonic() + 240
    while clip.poll() is None and time.monotonic() < deadline:
        if not seen or seen[-1] != clip.job.done:
            seen.append(clip.job.done)
        time.sleep(0.05)
    assert clip.poll() == 0, clip.job.errors
    clip.finish()
    assert (tmp_path / "clip.mp4").stat().st_size > 1000
    assert clip.job.total == 12 and len(set(seen)) >= 3, seen  # progress came frame by frame
    assert scene_settings(scene, obj) == before
