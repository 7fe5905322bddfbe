"""hyojo.blender.speech_keys in real Blender: replacing utterances finds the overlapping strips by
binary search (the artist's strips untouched), and a long script keys in time linear in its lines."""
import time

import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import addon, keyed_face, model_path  # noqa: F401,E402


def _strip(track, name, start, length, tagged):
    from hyojo.blender import speech_keys
    from hyojo.blender.compat import key_action
    action = key_action(name)
    if tagged:
        action[speech_keys.UTTERANCE_TAG] = name
    strip = track.strips.new(name, start, action)
    strip.frame_end = start + length
    return strip


def test_remove_utterances_takes_exactly_the_overlapping_hyojo_strips(keyed_face):
    from hyojo.blender import speech_keys
    key = keyed_face.data.shape_keys
    ad = key.animation_data or key.animation_data_create()
    hyojo_track, artist_track = ad.nla_tracks.new(), ad.nla_tracks.new()
    for i in range(200):  # Hyojo's strips at 10 i .. 10 i + 8, the artist's over all of them
        _strip(hyojo_track, "h%03d" % i, 10000 + 10 * i, 8, True)
    _strip(artist_track, "artist", 10000, 2000, False)
    assert speech_keys.remove_utterances(key, 10000 + 10 * 50 + 8, 10000 + 10 * 53) == 4  # 50 (its last frame) to 53
    names = [s.name for s in hyojo_track.strips]
    assert len(names) == 196 and {"h050", "h051", "h052", "h053"}.isdisjoint(names)
    assert "h049" in names and "h054" in names
    assert [s.name for s in artist_track.strips] == ["artist"]
    assert speech_keys.remove_utterances(key, 0, 9999) == 0
    assert speech_keys.remove_utterances(key, 0, 10**6) == 196 and [s.name for s in artist_track.strips] == ["artist"]
    ad.nla_tracks.remove(hyojo_track)
    ad.nla_tracks.remove(artist_track)


def test_a_long_script_keys_in_time_linear_in_its_lines(keyed_face, tmp_path):
    """1,500 lines within 30 s (measured 5.8 s for 800 lines on a loaded 2-core machine; before
    the binary search, replacing overlaps looked at every strip of the timeline: 12.6 s)."""
    import hyojo.api as api
    words = ["だいがく", "アメリカ", "イタリア", "ソビエト", "ほうせい"]
    script = tmp_path / "long.txt"
    script.write_text("\n".join(words[i % 5] for i in range(1500)) + "\n", encoding="utf-8")
    began = time.perf_counter()
    results = api.animate_script(keyed_face, str(script), start_frame=1)
    seconds = time.perf_counter() - began
    assert len(results) == 1500 and not any("error" in r for r in results)
    assert all(a["end_frame"] < b["start_frame"] for a, b in zip(results, results[1:]))
    assert seconds < 30, "%.1f s for 1,500 lines" % seconds
