"""Test recordings whose timing is known: espeak-ng saying a text at another rate, pitch or voice,
after silence, in room noise, or resampled, with the true time of every mora.

No human recordings come with Hyojo, so the aligner (recording.py) is measured on these: each is
aligned to the default rendering of its text, and its found mora starts are compared with the
true ones (the tests and `make bench-align`). Synthetic speech is easier than a person.
"""
import math
from dataclasses import dataclass

import numpy as np

from . import voice

# A few lines of everyday Japanese, with pauses, long vowels, ン and ッ.
SENTENCES = ("きょうは、いいてんきですね。さんぽにいきましょう",
             "だいがくでにほんごをべんきょうしています",
             "あしたのあさ、えきのまえでまっています",
             "コーヒーをいっぱいください",
             "しんかんせんのきっぷをかいました")


@dataclass
class Condition:
    """How a test recording differs from the default rendering."""
    name: str
    rate: int = voice.DEFAULT_RATE
    pitch: int = voice.DEFAULT_PITCH
    voice: str = voice.DEFAULT_VOICE
    lead: float = 0.5          # seconds of silence before the speech
    snr_db: float = None       # room noise at this signal-to-noise ratio
    sample_rate: int = None    # resampled to this rate


CONDITIONS = (
    Condition("120 words/min", rate=120), Condition("150 words/min", rate=150), Condition("220 words/min", rate=220),
    Condition("pitch 20", pitch=20), Condition("pitch 85", pitch=85),
    Condition("voice ja+m3", voice="ja+m3"), Condition("voice ja+f2", voice="ja+f2"),
    Condition("2 s leading silence", rate=150, lead=2.0), Condition("room noise 20 dB SNR", rate=150, snr_db=20.0),
    Condition("16 kHz", rate=190, sample_rate=16000), Condition("44.1 kHz", rate=190, sample_rate=44100),
    Condition("48 kHz", rate=190, sample_rate=48000),
    Condition("all at once: ja+m3, 130 words/min, 1 s, 20 dB, 48 kHz", rate=130, voice="ja+m3", lead=1.0,
              snr_db=20.0, sample_rate=48000),
)


def resample(samples, rate, new_rate):
    """Band-limited resampling through the FFT (exact for a signal below both Nyquist limits). The
    signal is padded to (rate / g) x 2^k samples, g = gcd of the rates, so both transforms have
    small prime factors and stay fast."""
    g = math.gcd(int(rate), int(new_rate))
    up, down = int(new_rate) // g, int(rate) // g
    length = down
    while length < len(samples):
        length *= 2
    padded = np.zeros(length)
    padded[:len(samples)] = samples
    n = length // down * up
    spectrum = np.fft.rfft(padded)
    keep = min(len(spectrum), n // 2 + 1)
    out = np.zeros(n // 2 + 1, complex)
    out[:keep] = spectrum[:keep]
    y = np.fft.irfft(out, n) * (n / float(length))
    return y[:int(round(len(samples) * up / float(down)))].astype(np.float32)


def room_noise(n, rate, rng):
    """Noise with a room's falling spectrum (pink, 1/f power) rather than white hiss."""
    length = 1 << max(1, (n - 1).bit_length())  # a power of two: a fast transform
    spectrum = np.fft.rfft(rng.standard_normal(length))
    f = np.fft.rfftfreq(length, 1.0 / rate)
    spectrum[1:] /= np.sqrt(f[1:] / f[1])
    spectrum[0] = 0
    return np.fft.irfft(spectrum, length)[:n]


def starts(timeline):
    """The start of every sounding mora and the end of the last: the boundaries that are scored."""
    sounding = [t for t in timeline.morae if not t.mora.is_pause]
    return np.array([t.start for t in sounding] + [sounding[-1].end])


def make_recording(morae, condition, seed=0):
    """(samples, sample_rate, true boundaries in seconds) of `morae` said under `condition`."""
    speech = voice.speak_morae(morae, condition.rate, condition.pitch, condition.voice)
    rate = speech.sample_rate
    x = np.concatenate([np.zeros(int(condition.lead * rate), np.float32), speech.samples,
                        np.zeros(int(0.3 * rate), np.float32)])
    if condition.snr_db is not None:
        noise = room_noise(len(x), rate, np.random.default_rng(seed))
        power = np.mean(speech.samples.astype(float) ** 2)
        x = x + (noise * np.sqrt(power / 10 ** (condition.snr_db / 10) / np.mean(noise ** 2))).astype(np.float32)
    if condition.sample_rate:
        x, rate = resample(x, rate, condition.sample_rate), condition.sample_rate
    return x.astype(np.float32), rate, starts(speech.timeline) + condition.lead
