"""hyojo.core.speech.recording: a recording of a text is timed within the bounds on test signals
whose truth is known, and a recording of something else is refused."""
import numpy as np
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech import known_signals, recording
from hyojo.core.speech.morae import text_to_morae

# The bounds: median mora-boundary error 20 ms, 95th percentile 60 ms (a frame at 24 fps is 42 ms).
MEDIAN_BOUND, P95_BOUND = 0.020, 0.060


@pytest.mark.parametrize("condition", known_signals.CONDITIONS, ids=lambda c: c.name)
def test_aligns_within_bounds(condition):
    errors = []
    for k, text in enumerate(known_signals.SENTENCES[:3]):
        morae = text_to_morae(text)
        samples, rate, truth = known_signals.make_recording(morae, condition, seed=k)
        timeline, report = recording.align_samples(samples, rate, morae)
        errors.extend(np.abs(known_signals.starts(timeline) - truth))
        assert report["confidence"] >= recording.MIN_CONFIDENCE
        assert -0.15 < report["speech_start"] - condition.lead < 0.1  # the margin kept before the speech
    assert np.median(errors) <= MEDIAN_BOUND, condition.name
    assert np.percentile(errors, 95) <= P95_BOUND, condition.name


def test_another_sentence_is_refused():
    said = known_signals.SENTENCES
    for k, text in enumerate(said):
        other = said[(k + 1) % len(said)]
        samples, rate, _ = known_signals.make_recording(text_to_morae(other), known_signals.CONDITIONS[1])
        with pytest.raises(HyojoError, match="does not match the text|cannot be the same line"):
            recording.align_samples(samples, rate, text_to_morae(text))


def test_silence_and_noise_are_refused():
    morae = text_to_morae("だいがくでにほんごをべんきょうしています")
    with pytest.raises(HyojoError, match="line.wav: no speech found in the recording"):
        recording.align_samples(np.zeros(48000, np.float32), 16000, morae, name="line.wav")
    noise = known_signals.room_noise(3 * 16000, 16000, np.random.default_rng(1)).astype(np.float32) * 0.1
    with pytest.raises(HyojoError, match="no speech found|does not match"):
        recording.align_samples(noise, 16000, morae)


def test_align_wav_reads_any_common_file(tmp_path):
    from hyojo.core.speech import voice
    morae = text_to_morae("コーヒーをいっぱいください")
    samples, rate, truth = known_signals.make_recording(morae, known_signals.CONDITIONS[-1])
    path = tmp_path / "take1.wav"
    voice.write_wav(path, samples, rate)
    timeline, report = recording.align_wav(path, morae, fps=30)
    assert timeline.fps == 30 and timeline.source == "recording"
    assert np.median(np.abs(known_signals.starts(timeline) - truth)) <= MEDIAN_BOUND
    assert timeline.duration == pytest.approx(len(samples) / rate)
    with pytest.raises(HyojoError, match="missing.wav: cannot open"):
        recording.align_wav(tmp_path / "missing.wav", morae)
