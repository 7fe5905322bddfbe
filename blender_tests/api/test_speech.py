"""hyojo.api.speech in real Blender: the paper's ten words, VOICEVOX and .lab timing, sound, scripts
and baked speech."""
import json
import struct
import wave

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

from hyojo.core.expressions import LEARNT_EXPRESSIONS  # noqa: E402

PAPER_WORDS = [  # word, vowel targets in order, number of lip closures
    ("大学", "aiau", 0), ("アメリカ", "aeia", 1), ("イタリア", "iaia", 0), ("キネクト", "ieuo", 0),
    ("ウミガメ", "uiae", 2), ("ブラジル", "uaiu", 1), ("映像", "eiou", 0), ("エジプト", "eiuo", 1),
    ("ソビエト", "oieo", 1), ("法政", "oue", 0)]


@pytest.fixture
def face(keyed_face):
    return keyed_face


def curves(action):
    """(frames, weights (n, 7)) read back from the action's F-curves, at every frame it spans."""
    fcurves = {fc.data_path.split('"')[1]: fc for fc in action.fcurves}
    first, last = action.frame_range
    frames = np.arange(int(round(first)), int(round(last)) + 1)
    weights = np.stack([[fcurves[e].evaluate(f) for e in LEARNT_EXPRESSIONS] for f in frames])
    return frames, weights


@pytest.mark.parametrize("word, vowels, closures", PAPER_WORDS)
def test_paper_words_on_the_timeline(face, word, vowels, closures):
    import hyojo.api as api
    # the paper spells its words as kana write them (映像 e i o u): spelling mode
    result = api.animate_text(face, word, start_frame=100, spelling=True)
    action = bpy.data.actions[result["action"]]
    frames, weights = curves(action)
    assert np.all(weights.sum(axis=1) <= 1.0 + 1e-6) and np.all(weights >= -1e-6)
    assert np.all(weights[0] == 0) and np.all(weights[-1] == 0), "starts and ends at neutral"
    targets = [(f - 100, kind) for f, kind in result["targets"]]
    said = ""
    for frame, kind in targets:
        w = weights[int(frame - frames[0])]
        if kind == "vowel":
            k = int(np.argmax(w))
            assert w[k] == pytest.approx(1.0, abs=1e-6), (word, frame, w)  # exact at its target frame
            said += LEARNT_EXPRESSIONS[k]
        elif kind == "closure":
            assert np.all(np.abs(w) < 1e-6), (word, frame, w)
    assert said.startswith(vowels) and len(said) <= len(vowels) + 1, (word, said)  # 法政 ends on e-i
    assert sum(kind == "closure" for _, kind in targets) == closures, (word, targets)
    # The NLA strip plays it at frame 100 on.
    strip = next(s for t in face.data.shape_keys.animation_data.nla_tracks for s in t.strips if s.action == action)
    assert strip.frame_start == 100


def test_rerun_replaces_only_hyojo_strips(face):
    import hyojo.api as api
    key = face.data.shape_keys
    mine = bpy.data.actions.new("artist blink")
    mine.fcurves.new('key_blocks["a"].value').keyframe_points.insert(1, 0.2)
    artist = key.animation_data_create().nla_tracks.new()
    artist.name = "artist"
    artist.strips.new("blink", 300, mine)
    api.animate_text(face, "あいうえお", start_frame=300)
    api.animate_text(face, "あいうえお", start_frame=302)
    hyojo_strips = [s for t in key.animation_data.nla_tracks for s in t.strips
                    if s.action and "hyojo_utterance" in s.action and s.frame_start >= 300]
    assert [s.frame_start for s in hyojo_strips] == [302]
    assert [s.action.name for s in artist.strips] == ["artist blink"]


def write_wav(path, seconds, rate=24000):
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(struct.pack("<%dh" % int(seconds * rate), *([0] * int(seconds * rate))))


def mora(text, consonant, c_len, vowel, v_len):
    return {"text": text, "consonant": consonant, "consonant_length": c_len, "vowel": vowel, "vowel_length": v_len,
            "pitch": 5.5}


def test_voicevox_timing_and_sound(face, tmp_path):
    import hyojo.api as api
    # ダイガク with VOICEVOX's documented audio_query fields (speedScale 1, 0.1 s of silence before).
    query = {"accent_phrases": [{"moras": [mora("ダ", "d", 0.06, "a", 0.12), mora("イ", None, None, "i", 0.10),
                                           mora("ガ", "g", 0.05, "a", 0.11), mora("ク", "k", 0.07, "U", 0.08)],
                                 "accent": 1, "pause_mora": None, "is_interrogative": False}],
             "speedScale": 1.0, "pitchScale": 0.0, "intonationScale": 1.0, "volumeScale": 1.0,
             "prePhonemeLength": 0.1, "postPhonemeLength": 0.1, "outputSamplingRate": 24000,
             "outputStereo": False, "kana": "ダ'イガク"}
    qpath = tmp_path / "daigaku.json"
    qpath.write_text(json.dumps(query, ensure_ascii=False))
    wav = tmp_path / "daigaku.wav"
    write_wav(wav, 0.8)
    scene = bpy.context.scene
    scene.render.fps = 30
    try:
        result = api.animate_voicevox(face, str(qpath), str(wav), start_frame=500)
        vowel_frames = [f - 500 for f, kind in result["targets"] if kind == "vowel"]
        expected = np.array([0.1 + 0.06, 0.1 + 0.18, 0.1 + 0.28 + 0.05, 0.1 + 0.44 + 0.07]) * 30
        assert np.all(np.abs(np.array(vowel_frames) - expected) <= 0.5 + 1e-6), (vowel_frames, expected)
        strips = scene.sequence_editor.sequences_all
        sound = [s for s in strips if s.type == "SOUND"]
        assert len(sound) == 1 and sound[0].frame_start == 500
    finally:
        scene.render.fps = 24


@pytest.mark.parametrize("units", ["seconds", "100ns"])
def test_lab_timing(face, tmp_path, units):
    import hyojo.api as api
    rows = [(0.0, 0.2, "sil"), (0.2, 0.25, "d"), (0.25, 0.4, "a"), (0.4, 0.5, "i"), (0.5, 0.55, "g"),
            (0.55, 0.7, "a"), (0.7, 0.76, "k"), (0.76, 0.85, "u"), (0.85, 1.1, "sil")]
    scale = 1e7 if units == "100ns" else 1.0
    fmt = "%d %d %s\n" if units == "100ns" else "%.7f %.7f %s\n"
    lab = tmp_path / ("daigaku_%s.lab" % units)
    lab.write_text("".join(fmt % (a * scale, b * scale, p) for a, b, p in rows))
    result = api.animate_lab(face, str(lab), start_frame=700)
    vowel_frames = [f - 700 for f, kind in result["targets"] if kind == "vowel"]
    expected = np.array([0.25, 0.4, 0.55, 0.76]) * 24
    assert np.all(np.abs(np.array(vowel_frames) - expected) <= 0.5 + 1e-6), (vowel_frames, expected)


def test_script_lines_and_errors(face, tmp_path):
    import hyojo.api as api
    script = tmp_path / "clip.txt"
    script.write_text("# a clip\n0.5 だいがく\nアメリカ [smile 0.5]\nbad☃line\n10 ソビエト [rate 8]\n", encoding="utf-8")
    results = api.animate_script(face, str(script), start_frame=1000)
    assert [r["line"] for r in results] == [2, 3, 4, 5]
    # a character that cannot be said no longer refuses its line: a pause and a warning naming it
    assert "error" not in results[2] and any("'☃' at position 3" in w for w in results[2]["warnings"])
    assert results[0]["start_frame"] == 1000 + 12 and results[3]["start_frame"] == 1000 + 240
    assert results[1]["start_frame"] > results[0]["end_frame"]
    frames, weights = curves(bpy.data.actions[results[1]["action"]])
    assert weights[:, LEARNT_EXPRESSIONS.index("smile_closed")].max() == pytest.approx(0.5)
    assert np.all(weights.sum(axis=1) <= 1 + 1e-6)
    srt = tmp_path / "clip.srt"
    srt.write_text("1\n00:00:01,000 --> 00:00:01,600\nえいぞう\n\n2\n00:00:03,000 --> 00:00:04,000\nほうせい\n",
                   encoding="utf-8")
    results = api.animate_script(face, str(srt), start_frame=2000)
    assert [r["start_frame"] for r in results] == [2024, 2072]
    assert results[0]["end_frame"] <= 2000 + 1.6 * 24 + 1


def test_reading_warnings_and_spelling(face):
    import hyojo.api as api
    result = api.animate_text(face, "去々年", start_frame=4000)
    assert result["morae"] > 0 and "'去々' at position 0" in result["warnings"][0]
    said = api.animate_text(face, "映像", start_frame=4100)
    spelled = api.animate_text(face, "映像", start_frame=4200, spelling=True)
    assert said["warnings"] == [] and [k for _, k in said["mora_frames"]] == ["エ", "ー", "ゾ", "ー"]
    assert [k for _, k in spelled["mora_frames"]] == ["エ", "イ", "ゾ", "ウ"]


def test_baked_speech_matches_the_generated_sequence(face):
    """Baked mode: per-frame shapes; a ramp from neutral into 'a' equals model.sequence exactly
    (the RBF model's curved path, not a linear blend of the final shape)."""
    import hyojo.api as api
    from hyojo.blender import shape_keys
    model = api.load_model(bpy.context.scene.hyojo.model_path)
    assert model.method == "rbf"
    result = api.animate_text(face, "あ", start_frame=3000, bake=True, model=model,
                             strengths={"a": face.hyojo.strength_a})
    first_vowel = next(f for f, kind in result["targets"] if kind == "vowel") - 3000
    basis = shape_keys.basis_positions(face)
    expected = model.sequence(basis, "a", face.hyojo.strength_a, frames=first_vowel)
    for i in range(first_vowel + 1):
        block = face.data.shape_keys.key_blocks["hyojo_bake:あ:%04d" % i]
        co = np.empty(3 * len(block.data), np.float32)
        block.data.foreach_get("co", co)
        np.testing.assert_allclose(co.reshape(-1, 3), expected[i], atol=2e-5)
    # The curve is not the straight line to the final shape half way.
    half = model.displacement_at("a", 1.0, 0.5)
    assert np.abs(half - 0.5 * model.displacement("a", 1.0)).max() > 1e-4
