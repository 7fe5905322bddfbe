"""hyojo.api.speech's voices in real Blender: espeak-ng's WAV as a sound strip with keys in its
timing, and lip sync to a recording (keys at the aligned times, a mismatched one refused)."""
import numpy as np
import pytest

bpy = pytest.importorskip("bpy")

from hyojo.core.speech import known_signals, voice  # noqa: E402
from hyojo.core.speech.morae import text_to_morae  # noqa: E402


@pytest.fixture
def face(keyed_face):
    return keyed_face


def sound_strips(scene, frame):
    from hyojo.blender.speech_keys import sequencer_strips
    editor = scene.sequence_editor
    return [s for s in sequencer_strips(editor, nested=True) if s.type == "SOUND" and s.frame_start == frame] \
        if editor else []


def vowel_frames(result, start):
    return np.array([f - start for f, kind in result["targets"] if kind == "vowel"], float)


def test_espeak_voice_is_a_sound_strip_and_the_keys_follow_it(face, tmp_path):
    import hyojo.api as api
    wav = tmp_path / "voice" / "line.wav"
    result = api.animate_espeak(face, "ブラジル", str(wav), start_frame=700, rate=150)
    assert result["wav"] == str(wav) and wav.exists()
    samples, rate = voice.read_wav(wav)
    assert rate == 22050 and len(samples) > 0.4 * rate
    (strip,) = sound_strips(bpy.context.scene, 700)
    assert bpy.path.abspath(strip.sound.filepath) == str(wav)
    # the vowel targets sit on espeak-ng's vowel times (the same reading said again)
    expected = [t.vowel_start * 24 for t in voice.speak_text("ブラジル", rate=150).timeline.morae]
    # (to the nearest frame; the first within one, as a mouth at rest takes two frames to open:
    # no key moves more than 0.6 of its range in a frame)
    error = np.abs(vowel_frames(result, 700) - expected)
    assert error[0] <= 1.0 + 1e-6 and np.all(error[1:] <= 0.5 + 1e-6), error


def test_recording_is_keyed_at_the_aligned_times(face, tmp_path):
    import hyojo.api as api
    text = "あしたのあさ、えきのまえでまっています"
    morae = text_to_morae(text)
    condition = known_signals.Condition("test", rate=140, voice="ja+m3", lead=1.0, snr_db=20.0, sample_rate=44100)
    samples, rate, _ = known_signals.make_recording(morae, condition)
    wav = tmp_path / "take.wav"
    voice.write_wav(wav, samples, rate)
    result = api.animate_recording(face, str(wav), text, start_frame=900)
    assert result["alignment"]["confidence"] > 0.3
    assert len(sound_strips(bpy.context.scene, 900)) == 1
    truth = [condition.lead + t.vowel_start
             for t in voice.speak_morae(morae, condition.rate, condition.pitch, condition.voice).timeline.morae
             if t.mora.vowel and not t.mora.is_pause]
    found = vowel_frames(result, 900) / 24
    assert len(found) == len(truth)
    assert np.median(np.abs(found - truth)) <= 1 / 24 and np.max(np.abs(found - truth)) <= 2 / 24


def test_a_recording_of_another_line_is_refused_and_nothing_keyed(face, tmp_path):
    import hyojo.api as api
    from hyojo.core.errors import HyojoError
    speech = voice.speak_text("コーヒーをいっぱいください", rate=150)
    wav = tmp_path / "other.wav"
    voice.write_wav(wav, speech.samples, speech.sample_rate)
    key = face.data.shape_keys
    strips_before = sum(len(t.strips) for t in key.animation_data.nla_tracks) if key.animation_data else 0
    with pytest.raises(HyojoError, match="other.wav: the recording does not match the text"):
        api.animate_recording(face, str(wav), "しんかんせんのきっぷをかいました", start_frame=1300)
    assert not sound_strips(bpy.context.scene, 1300)
    strips_after = sum(len(t.strips) for t in key.animation_data.nla_tracks) if key.animation_data else 0
    assert strips_after == strips_before
