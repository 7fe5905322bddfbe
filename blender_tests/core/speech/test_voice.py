"""hyojo.core.speech.voice: espeak-ng says Hyojo's reading, every mora is timed, the WAV is written."""
import numpy as np
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech import voice
from hyojo.core.speech.morae import text_to_morae


def test_speaks_a_text_with_each_mora_timed():
    speech = voice.speak_text("きょうは、いいてんきですね。コーヒーをいっぱいください")
    assert speech.sample_rate == 22050
    morae = speech.timeline.morae
    assert [t.mora.text for t in morae][:4] == ["キョ", "ー", "ワ", "、"]
    assert speech.timeline.source == "espeak-ng"
    starts = np.array([t.start for t in morae])
    ends = np.array([t.end for t in morae])
    assert np.all(np.diff(starts) > 0) and np.all(ends[:-1] <= starts[1:] + 1e-9)
    assert all(t.start <= t.vowel_start <= t.end for t in morae)
    assert all(t.end - t.start > 0.02 for t in morae if not t.mora.is_pause)
    assert morae[-1].end <= speech.duration
    # the pause 、 is silence in the audio: quieter than the morae around it
    pause = next(t for t in morae if t.mora.text == "、")
    inside = speech.samples[int(pause.start * 22050) + 200:int(pause.end * 22050) - 200]
    assert np.sqrt(np.mean(inside ** 2)) < 0.1 * np.sqrt(np.mean(speech.samples ** 2))


def test_kanji_are_said_as_hyojo_reads_them():
    speech = voice.speak_text("大学")
    assert [t.mora.text for t in speech.timeline.morae] == ["ダ", "イ", "ガ", "ク"]


def test_rate_pitch_and_voice_change_the_speech():
    morae = text_to_morae("だいがくでべんきょうします")
    slow, fast = voice.speak_morae(morae, rate=120), voice.speak_morae(morae, rate=220)
    assert slow.duration > 1.5 * fast.duration
    assert slow.timeline.morae[-1].end > 1.5 * fast.timeline.morae[-1].end
    low, high = voice.speak_morae(morae, pitch=10), voice.speak_morae(morae, pitch=90)
    assert not np.array_equal(low.samples[:2000], high.samples[:2000])
    voice.speak_morae(morae, voice="ja+f2")
    with pytest.raises(HyojoError, match="no voice 'xx'"):
        voice.speak_morae(morae, voice="xx")
    with pytest.raises(HyojoError, match="voice rate must be 80-450"):
        voice.speak_morae(morae, rate=30)
    with pytest.raises(HyojoError, match="voice pitch must be 0-100"):
        voice.speak_morae(morae, pitch=150)
    with pytest.raises(HyojoError, match="nothing to say"):
        voice.speak_morae(text_to_morae("。"))


def test_wav_round_trip(tmp_path):
    speech = voice.speak_text("アメリカ")
    path = tmp_path / "line.wav"
    voice.write_wav(path, speech.samples, speech.sample_rate)
    samples, rate = voice.read_wav(path)
    assert rate == speech.sample_rate and len(samples) == len(speech.samples)
    assert np.max(np.abs(samples - speech.samples)) < 1e-4
    (tmp_path / "bad.wav").write_bytes(b"RIFF\0\0\0\0WAVEjunk")
    with pytest.raises(HyojoError, match="bad.wav: no fmt chunk"):
        voice.read_wav(tmp_path / "bad.wav")
