"""Lip sync to a recording: when each mora of a known text is said in the artist's own WAV.

The method of the aeneas forced aligner: espeak-ng says the same text (voice.py), MFCCs of both
are warped onto each other (banded DTW, native/core/.../speech/alignment), and the synthetic
morae's times are carried along the warping path into the recording. A recording that does not
match the text (another line, silence, noise) is refused rather than keyed.
"""
import numpy as np

from ... import native
from ..errors import HyojoError, native_call
from . import voice

# The alignment's confidence is 1 - (mean warping cost) / (the same cost against the rendering
# played backwards). espeak-ng renderings of the same text score 0.28-0.80 (its female variant
# ja+f2 the lowest), another sentence of similar length at most 0.23 (two lines both ending in
# ています); silence and noise are refused before that (docs/speech.md). A person differs from
# espeak-ng more than ja+f2 does, so lower the bar (min_confidence, --min-confidence) for a
# recording that is refused though it says the text.
MIN_CONFIDENCE = 0.26


def align_samples(samples, sample_rate, morae, fps=24, min_confidence=MIN_CONFIDENCE, name="recording"):
    """Times `morae` in a recording (float32 samples at sample_rate) -> (Timeline, report dict with
    confidence, cost, baseline and where the speech starts and ends)."""
    reference = voice.speak_morae(morae, fps=fps)
    times = [t for tm in reference.timeline.morae for t in (tm.start, tm.vowel_start, tm.end)]
    options = native.load().AlignOptions(min_confidence=float(min_confidence))
    try:
        result = native_call(native.load().align_to_synthetic, np.ascontiguousarray(samples, np.float32),
                             int(sample_rate), reference.samples, reference.sample_rate, times, options)
    except HyojoError as error:
        raise HyojoError("%s: %s" % (name, error)) from None
    # the warp is monotone, but averaging path rows can leave a boundary a hair before the last
    mapped = np.maximum.accumulate(np.asarray(result["times"], float)).reshape(-1, 3)
    duration = len(samples) / float(sample_rate)
    timeline = voice.timeline_from(morae, mapped.tolist(), duration, fps, "recording")
    report = {k: round(float(result[k]), 4) for k in ("confidence", "cost", "baseline", "speech_start", "speech_end")}
    return timeline, report


def align_wav(path, morae, fps=24, min_confidence=MIN_CONFIDENCE):
    """Times `morae` in the WAV file at `path` (see align_samples)."""
    samples, sample_rate = voice.read_wav(path)
    return align_samples(samples, sample_rate, morae, fps, min_confidence, name=str(path))
