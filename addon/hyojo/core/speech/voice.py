"""A voice for any text: espeak-ng speaks Hyojo's reading, and each mora's time comes with it.

espeak-ng is a formant synthesiser: robotic, but offline and in Debian, so any clip can have sound
and timing that match. The reading is Hyojo's own (kanji read by MeCab), passed to espeak-ng as
kana; espeak-ng's phoneme events are grouped into Hyojo's morae in native code
(native/core/.../speech/mora_mapping), so the keys and the sound come from one reading.
"""
import math
from dataclasses import dataclass

import numpy as np

from ... import native
from ..errors import HyojoError, native_call
from .timing import Timeline, TimedMora, to_frame

# espeak-ng's own defaults: 175 words a minute (about 7 morae a second in Japanese) and pitch 50
# of 0-100. The accepted ranges are espeak-ng's.
DEFAULT_VOICE = "ja"
DEFAULT_RATE = 175
DEFAULT_PITCH = 50
RATE_RANGE = (80, 450)


@dataclass
class Speech:
    """Mono float32 samples, their rate, and the timing of the morae said in them."""
    samples: np.ndarray
    sample_rate: int
    timeline: Timeline

    @property
    def duration(self):
        return len(self.samples) / float(self.sample_rate)


def mora_specs(morae):
    """Morae as the native code takes them: (text, kind, consonant, vowel) tuples."""
    return [(m.text, m.kind, m.consonant, m.vowel or "") for m in morae]


def voice_options(rate=DEFAULT_RATE, pitch=DEFAULT_PITCH, voice=DEFAULT_VOICE):
    """Checked espeak-ng options (rate in words a minute, pitch 0-100, a voice such as ja or ja+f2)."""
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not math.isfinite(rate) \
            or not RATE_RANGE[0] <= rate <= RATE_RANGE[1]:
        raise HyojoError("voice rate must be %d-%d words a minute (espeak-ng's default %d), got %r"
                         % (RATE_RANGE + (DEFAULT_RATE, rate)))
    if isinstance(pitch, bool) or not isinstance(pitch, (int, float)) or not math.isfinite(pitch) \
            or not 0 <= pitch <= 100:
        raise HyojoError("voice pitch must be 0-100 (espeak-ng's default %d), got %r" % (DEFAULT_PITCH, pitch))
    if not isinstance(voice, str) or not voice:
        raise HyojoError("voice must be an espeak-ng voice name such as ja or ja+f2, got %r" % (voice,))
    return native.load().VoiceOptions(voice=voice, rate=int(round(rate)), pitch=int(round(pitch)))


def timeline_from(morae, times, duration, fps, source):
    """A Timeline of `morae` at `times` [(start, vowel_start, end)] in seconds."""
    out = [TimedMora(m, s, v, e, to_frame(s, fps), to_frame(e, fps)) for m, (s, v, e) in zip(morae, times)]
    return Timeline(out, float(duration), fps, source)


def speak_morae(morae, rate=DEFAULT_RATE, pitch=DEFAULT_PITCH, voice=DEFAULT_VOICE, fps=24):
    """Say `morae` (hyojo.core.speech.morae.Mora) with espeak-ng -> Speech. A mora espeak-ng's
    phonemes cannot be mapped onto is an error naming it."""
    if not any(not m.is_pause for m in morae):
        raise HyojoError("nothing to say: the text has no morae")
    options = voice_options(rate, pitch, voice)
    samples, sample_rate, times = native_call(native.load().speak_morae, mora_specs(morae), options)
    return Speech(samples, sample_rate, timeline_from(morae, times, len(samples) / sample_rate, fps, "espeak-ng"))


def speak_text(text, rate=DEFAULT_RATE, pitch=DEFAULT_PITCH, voice=DEFAULT_VOICE, fps=24, spelling=False,
               dictionary=None, warnings=None):
    """Say any Japanese text (kana, romaji, kanji read by MeCab) -> Speech; words read by a fallback
    are appended to `warnings`."""
    from .morae import text_to_morae
    morae = text_to_morae(text, spelling=spelling, dictionary=dictionary, warnings=warnings)
    return speak_morae(morae, rate, pitch, voice, fps)


def write_wav(path, samples, sample_rate):
    """16-bit mono WAV, written atomically."""
    native_call(native.load().write_wav, str(path), np.ascontiguousarray(samples, np.float32), int(sample_rate))


def read_wav(path):
    """A WAV file (any common depth and rate; channels averaged) -> (float32 samples, sample_rate)."""
    return native_call(native.load().read_wav, str(path))
