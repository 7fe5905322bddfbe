"""When each mora is said: a plan at a steady rate, or timings read from VOICEVOX or a .lab file.

All three give a Timeline: per mora its start, the start of its vowel, and its end, in seconds
and in frames (frames count from 0 at time 0; the Blender side adds the scene's first frame).
"""
import json
import math
import re
from dataclasses import dataclass, field
from typing import List, Optional

from ..errors import HyojoError
from .morae import LONG_PAUSE, PAUSES, SHORT_PAUSE, WORD_GAP, Mora, kana_for, make_mora, mark_context

# Everyday Japanese runs at about 7-8 morae a second, careful read speech (news, lessons) at 5-6.
# 6.5 sits at the slow end of natural: each mouth shape then holds for 3-4 frames at 24 fps,
# long enough to read on screen, while the speech still sounds conversational rather than
# dictated. Use a VOICEVOX query or a .lab file when the timing must match real audio.
MORAE_PER_SECOND_DEFAULT = 6.5

# Pause lengths in morae. Readers hold 、 for about one and a half beats and 。 (or ! ? and a new
# line) for about three, which matches VOICEVOX's usual 、 pause of 0.2-0.4 s at ordinary speed.
# A space between words is barely a pause in speech; half a beat keeps words apart on the face.
PAUSE_MORAE = {WORD_GAP: 0.5, SHORT_PAUSE: 1.5, LONG_PAUSE: 3.0}

# Share of a cv mora spent on the consonant before the vowel's mouth shape is reached; VOICEVOX's
# voices give consonants 30-45% of a mora at speed 1.0.
CONSONANT_SHARE = 0.35

# VOICEVOX rounds every phoneme to whole frames of its 24000 Hz / 256 vocoder, half to even.
VOICEVOX_FRAME_RATE = 93.75
VOICEVOX_UPSPEAK_LENGTH = 0.15  # the rising mora VOICEVOX adds to questions (is_interrogative)

# Blender's last frame (MAXFRAME): a timing that ends past it cannot be keyed, so it is refused
# while reading, with the file and line, instead of failing deep inside Blender.
BLENDER_MAX_FRAME = 1048574
# The longest time any timing file may hold: no speech clip runs for a day, and a bound keeps
# a length like 1e308 from overflowing the frame arithmetic.
LONGEST_TIME_SECONDS = 24 * 3600.0

VOWEL_KANA = {"a": "ア", "i": "イ", "u": "ウ", "e": "エ", "o": "オ"}
LAB_SILENCE = ("sil", "silB", "silE", "#")
LAB_PAUSE = ("pau", "sp", "sps", "pause", "short_pause")
LAB_SOKUON = ("cl", "q", "Q")
LAB_CONSONANTS = {"k", "g", "s", "sh", "z", "j", "t", "ch", "ts", "d", "n", "h", "f", "b", "p", "m", "y", "r",
                  "w", "v", "ky", "gy", "ny", "hy", "by", "py", "my", "ry", "dy", "ty", "fy", "vy", "kw", "gw",
                  "zy", "sy"}
LAB_ONSET_ALIASES = {"zy": "j", "sy": "sh"}  # older Julius phone sets spell ジャ zya and シャ sya
# HTS labels count 100 ns, so even a one-phoneme utterance ends past 10,000 (1 ms) there, while
# integer seconds that large would be hours of speech.
HTS_MIN_END = 10000
SECONDS_PER_HTS_UNIT = 1e-7


def to_frame(seconds, fps):
    """Nearest frame to a time (halves round up, so a mora at 0.5 frames starts on frame 1)."""
    return int(math.floor(seconds * fps + 0.5))


@dataclass
class TimedMora:
    """A mora with times in seconds; the vowel's mouth shape is due at ``vowel_start``."""
    mora: Mora
    start: float
    vowel_start: float
    end: float
    start_frame: int
    end_frame: int
    pitch: Optional[float] = None  # VOICEVOX's pitch (log F0), when it is known; 0 is unvoiced
    added: bool = False  # said but not written: VOICEVOX's rising mora at the end of a question

    def to_dict(self, fps):
        d = self.mora.to_dict()
        d.update({"start": round(self.start, 6), "vowel_start": round(self.vowel_start, 6),
                  "end": round(self.end, 6), "start_frame": self.start_frame,
                  "vowel_frame": to_frame(self.vowel_start, fps), "end_frame": self.end_frame})
        if self.pitch is not None:
            d["pitch"] = self.pitch
        if self.added:
            d["added"] = True
        return d


@dataclass
class Timeline:
    """Timed morae and the length of the whole utterance (silence after the last mora included)."""
    morae: List[TimedMora] = field(default_factory=list)
    duration: float = 0.0
    fps: float = 24.0
    source: str = "plan"

    @property
    def duration_frames(self):
        return to_frame(self.duration, self.fps)

    def to_dict(self):
        return {"source": self.source, "fps": self.fps, "duration": round(self.duration, 6),
                "duration_frames": self.duration_frames, "morae": [m.to_dict(self.fps) for m in self.morae]}


def _check_fps(fps):
    if not isinstance(fps, (int, float)) or not math.isfinite(fps) or fps <= 0:
        raise HyojoError("fps must be a number above 0, got %r" % (fps,))


def _timed(mora, start, vowel_start, end, fps, pitch=None, where="timing"):
    if not (0 <= start <= end <= LONGEST_TIME_SECONDS) or to_frame(end, fps) > BLENDER_MAX_FRAME:
        raise HyojoError("%s: mora %r runs from %gs to %gs; times must be 0 or more and end within Blender's "
                         "frame %d at %g fps" % (where, mora.text, start, end, BLENDER_MAX_FRAME, fps))
    return TimedMora(mora, start, vowel_start, end, to_frame(start, fps), to_frame(end, fps), pitch)


def plan_timing(morae, rate=MORAE_PER_SECOND_DEFAULT, fps=24, pause_morae=None, start=0.0):
    """Even mora timing: every mora lasts 1/rate seconds, pauses PAUSE_MORAE[...] times that.

    Japanese is mora-timed, so ン, ッ and ー take a full beat like カ does. ``pause_morae`` overrides
    some of PAUSE_MORAE ({"、": 1.0}); ``start`` shifts the whole plan.
    """
    if not isinstance(rate, (int, float)) or not math.isfinite(rate) or rate <= 0:
        raise HyojoError("rate must be a number of morae per second above 0 (everyday speech is about 8), "
                         "got %r" % (rate,))
    _check_fps(fps)
    weights = dict(PAUSE_MORAE)
    weights.update(pause_morae or {})
    beat = 1.0 / rate
    out, t = [], float(start)
    for k, mora in enumerate(morae):
        if mora.is_pause:
            if mora.text not in weights:
                raise HyojoError("pause %r (mora %d) has no length; give it one in pause_morae" % (mora.text, k))
            length = weights[mora.text] * beat
        else:
            length = beat
        vowel_start = t + CONSONANT_SHARE * length if mora.kind == "cv" else t
        out.append(_timed(mora, t, vowel_start, t + length, fps, where="timing plan"))
        t += length
    return Timeline(out, t, fps, "plan")


# ---- VOICEVOX audio_query -------------------------------------------------------------------

def read_voicevox_query(path):
    """Load a VOICEVOX audio_query JSON file (as saved from the engine's /audio_query)."""
    try:
        with open(path, encoding="utf-8-sig") as f:
            return json.load(f)
    except OSError as error:
        raise HyojoError("%s: cannot read the VOICEVOX query (%s)" % (path, error.strerror)) from None
    except ValueError as error:
        raise HyojoError("%s: not JSON (%s); save the engine's /audio_query answer as is" % (path, error)) from None
    except RecursionError:
        raise HyojoError("%s: JSON nested too deeply to be a VOICEVOX query" % path) from None


def _number(value, where, name, allow_none=False, minimum=0.0, maximum=LONGEST_TIME_SECONDS):
    if value is None and allow_none:
        return None
    if (isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)
            or not minimum <= value <= maximum):
        raise HyojoError("%s: %s must be a number from %g to %g, got %r" % (where, name, minimum, maximum, value))
    return float(value)


def _voicevox_mora(m, where):
    if not isinstance(m, dict):
        raise HyojoError("%s must be an object with text, consonant, vowel, vowel_length" % where)
    text, vowel, consonant = m.get("text"), m.get("vowel"), m.get("consonant")
    if not isinstance(text, str) or not isinstance(vowel, str) or not (consonant is None or isinstance(consonant, str)):
        raise HyojoError("%s: text and vowel must be strings and consonant a string or null, got %r"
                         % (where, {k: m.get(k) for k in ("text", "consonant", "vowel")}))
    consonant = consonant or ""
    if vowel == "pau":
        mora = make_mora(PAUSES.get(text, SHORT_PAUSE), "", None, "pause")
    elif vowel == "N":
        mora = make_mora(text, "", None, "hatsuon")
    elif vowel == "cl":
        mora = make_mora(text, "", None, "sokuon")
    elif vowel.lower() in VOWEL_KANA:
        # upper case vowels are devoiced (です's ス); the mouth still shapes them
        v = vowel.lower()
        kind = "long" if text == "ー" else ("cv" if consonant else "vowel")
        mora = make_mora(text, consonant, v, kind)
    else:
        raise HyojoError("%s: vowel %r is not a, i, u, e, o (or A..O), N, cl or pau" % (where, vowel))
    lengths = (_number(m.get("consonant_length"), where, "consonant_length", allow_none=True),
               _number(m.get("vowel_length"), where, "vowel_length"))
    pitch = m.get("pitch")
    return mora, lengths, (float(pitch) if isinstance(pitch, (int, float)) and not isinstance(pitch, bool) else None)


def timing_from_voicevox(query, fps=24, upspeak=True, engine_rounding=True, name="VOICEVOX query"):
    """A VOICEVOX audio_query (dict) -> Timeline matching the audio the engine makes from it.

    Lengths are divided by speedScale, with prePhonemeLength before the first mora and
    postPhonemeLength after the last (also scaled, as the engine does); pauseLength and
    pauseLengthScale of newer engines apply to pause morae. With ``upspeak`` the rising mora the
    engine adds to interrogative phrases is included (its synthesis default). With
    ``engine_rounding`` every phoneme is rounded to the engine's 93.75 Hz frames so times do not
    drift from the audio over a long sentence. Source spans index the concatenated mora texts.
    """
    _check_fps(fps)
    if not isinstance(query, dict) or not isinstance(query.get("accent_phrases"), list):
        raise HyojoError("%s: expected an object with accent_phrases[] (VOICEVOX /audio_query output)" % name)
    speed = _number(query.get("speedScale", 1.0), name, "speedScale", minimum=1e-3, maximum=1e3)
    pre = _number(query.get("prePhonemeLength", 0.1), name, "prePhonemeLength")
    post = _number(query.get("postPhonemeLength", 0.1), name, "postPhonemeLength")
    pause_length = _number(query.get("pauseLength"), name, "pauseLength", allow_none=True)
    pause_scale = _number(query.get("pauseLengthScale", 1.0), name, "pauseLengthScale", maximum=1e3)

    def seconds(length):
        length /= speed
        return round(length * VOICEVOX_FRAME_RATE) / VOICEVOX_FRAME_RATE if engine_rounding else length

    entries = []  # (mora, consonant seconds, vowel seconds, pitch)
    for p, phrase in enumerate(query["accent_phrases"]):
        where = "%s: accent_phrases[%d]" % (name, p)
        if not isinstance(phrase, dict) or not isinstance(phrase.get("moras"), list):
            raise HyojoError("%s must be an object with moras[]" % where)
        phrase_entries = []
        for k, m in enumerate(phrase["moras"]):
            mora, (c, v), pitch = _voicevox_mora(m, "%s.moras[%d]" % (where, k))
            phrase_entries.append([mora, c, v, pitch, False])
        last = phrase_entries[-1] if phrase_entries else None
        if upspeak and phrase.get("is_interrogative") and last and (last[3] or 0) > 0:
            tail = last[0]
            kind = tail.kind if tail.kind == "hatsuon" else "long"
            phrase_entries.append([make_mora("ー", "", tail.vowel, kind), None, VOICEVOX_UPSPEAK_LENGTH, last[3],
                                   True])
        if phrase.get("pause_mora") is not None:
            mora, (c, v), pitch = _voicevox_mora(phrase["pause_mora"], where + ".pause_mora")
            if mora.is_pause:
                v = (pause_length if pause_length is not None else v) * pause_scale
            phrase_entries.append([mora, c, v, pitch, False])
        entries.extend(phrase_entries)

    mark_context([e[0] for e in entries])
    out, t, pos = [], seconds(pre), 0
    for mora, c, v, pitch, added in entries:
        mora.source_span = (pos, pos + len(mora.text))
        pos += len(mora.text)
        c_len = seconds(c) if c is not None else 0.0
        v_len = seconds(v)
        out.append(_timed(mora, t, t + c_len, t + c_len + v_len, fps, pitch, where=name))
        out[-1].added = added
        t += c_len + v_len
    return Timeline(out, t + seconds(post), fps, "voicevox")


# ---- .lab phoneme labels ----------------------------------------------------------------------

def read_lab(path, fps=24, units="auto"):
    """Load a .lab file (see timing_from_lab)."""
    try:
        with open(path, encoding="utf-8-sig") as f:
            text = f.read()
    except OSError as error:
        raise HyojoError("%s: cannot read the label file (%s)" % (path, error.strerror)) from None
    except UnicodeDecodeError:
        raise HyojoError("%s: not a UTF-8 text label file" % path) from None
    return timing_from_lab(text, fps, units, name=str(path))


def _lab_units(rows, units, name):
    if units not in ("auto", "seconds", "100ns"):
        raise HyojoError("label units must be auto, seconds or 100ns, got %r" % units)
    if units != "auto":
        return SECONDS_PER_HTS_UNIT if units == "100ns" else 1.0
    tokens = [tok for _, a, b, _ in rows for tok in (a, b)]
    if all(re.fullmatch(r"[+-]?\d+", tok) for tok in tokens):
        return SECONDS_PER_HTS_UNIT if max(int(tok) for tok in tokens) > HTS_MIN_END else 1.0
    return 1.0


def _parse_lab(text, name):
    rows = []
    for number, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        fields = line.split()
        if len(fields) < 3:
            raise HyojoError("%s line %d: expected 'start end phoneme', got %r" % (name, number, line))
        phoneme = fields[2]
        full = re.search(r"-([^+\-^]+)\+", phoneme)
        if full:
            phoneme = full.group(1)  # HTS full-context label: the phoneme is between - and +
        rows.append((number, fields[0], fields[1], phoneme))
    if not rows:
        raise HyojoError("%s: no labels (lines of 'start end phoneme')" % name)
    return rows


def timing_from_lab(text, fps=24, units="auto", name="label"):
    """Phoneme labels -> Timeline, consonant + vowel phonemes grouped into morae.

    Each line is ``start end phoneme``: seconds as Julius segmentation-kit writes them
    (``0.0000000 0.1234567 a``), or 100 ns units as HTS/OpenJTalk labels (``0 1234567 a``).
    ``units='auto'`` takes integer-only files with times past 10,000 as 100 ns. Phonemes are the
    OpenJTalk/Julius set: a i u e o (A..O devoiced, a: .. o: long), N, cl/q, pau/sp, sil/silB/silE
    and consonants k g s sh z j t ch ts d n h f b p m y r w ky gy ny hy by py my ry ...; full-context
    labels are read by their current phoneme. Silence at the edges is not a mora; inside, sil is
    a long pause and pau a short one.
    """
    _check_fps(fps)
    rows = _parse_lab(text, name)
    scale = _lab_units(rows, units, name)
    segments = []
    previous_end = 0.0
    for number, a, b, phoneme in rows:
        try:
            start, end = float(a) * scale, float(b) * scale
        except ValueError:
            raise HyojoError("%s line %d: times %r %r are not numbers" % (name, number, a, b)) from None
        if not (math.isfinite(start) and math.isfinite(end)) or start < 0 or end > LONGEST_TIME_SECONDS:
            raise HyojoError("%s line %d: times %s..%s must be finite, 0 or more and at most %g s"
                             % (name, number, a, b, LONGEST_TIME_SECONDS))
        if end < start or start < previous_end - 1e-6:
            raise HyojoError("%s line %d: times %s..%s go backwards or overlap the line before" % (name, number, a, b))
        previous_end = end
        segments.append((number, start, end, phoneme))

    morae, onset = [], None  # onset: (line, start, name) of a consonant waiting for its vowel
    sounding = [k for k, s in enumerate(segments) if s[3] not in LAB_SILENCE + LAB_PAUSE]
    first, last = (sounding[0], sounding[-1]) if sounding else (len(segments), -1)
    for k, (number, start, end, phoneme) in enumerate(segments):
        base = phoneme.rstrip(":")
        is_vowel = base.lower() in VOWEL_KANA and len(base) == 1
        if onset and not is_vowel:
            joined = onset[2] + phoneme
            if phoneme in ("y", "w") and joined in LAB_CONSONANTS:
                onset = (onset[0], onset[1], joined)  # k + y split by some aligners
                continue
            raise HyojoError("%s line %d: consonant %r is followed by %r, not by a vowel"
                             % (name, onset[0], onset[2], phoneme))
        if phoneme in LAB_SILENCE or phoneme in LAB_PAUSE:
            if first < k < last:
                morae.append((make_mora(LONG_PAUSE if phoneme in LAB_SILENCE else SHORT_PAUSE, "", None, "pause"),
                              start, start, end))
        elif phoneme in LAB_SOKUON:
            morae.append((make_mora("ッ", "", None, "sokuon"), start, start, end))
        elif phoneme == "N":
            morae.append((make_mora("ン", "", None, "hatsuon"), start, start, end))
        elif is_vowel:
            v = base.lower()
            c_start, consonant = (onset[1], LAB_ONSET_ALIASES.get(onset[2], onset[2])) if onset else (start, "")
            onset = None
            mid = (start + end) / 2 if phoneme.endswith(":") else end
            text_kana = kana_for(consonant, v) or consonant + v
            morae.append((make_mora(text_kana, consonant, v, "cv" if consonant else "vowel"), c_start, start, mid))
            if phoneme.endswith(":"):
                morae.append((make_mora("ー", "", v, "long"), mid, mid, end))
        elif phoneme in LAB_CONSONANTS:
            onset = (number, start, phoneme)
        else:
            raise HyojoError("%s line %d: unknown phoneme %r (expected OpenJTalk/Julius phonemes such as a, k, sh, "
                             "N, cl, pau, sil)" % (name, number, phoneme))
    if onset:
        raise HyojoError("%s line %d: consonant %r ends the file without a vowel" % (name, onset[0], onset[2]))

    mark_context([m for m, _, _, _ in morae])
    out, pos = [], 0
    for mora, start, vowel_start, end in morae:
        mora.source_span = (pos, pos + len(mora.text))
        pos += len(mora.text)
        out.append(_timed(mora, start, vowel_start, end, fps, where=name))
    return Timeline(out, segments[-1][2], fps, "lab")


def attach_spans(timeline, morae):
    """Give imported morae the source spans of the same utterance read from text.

    Pairs the sounding morae in order; returns False (and changes nothing) when the counts differ,
    e.g. when the synthesizer read a word differently. Vowels may differ where the text is spelt
    エイゾウ and the voice says エーゾー; that is the voice's right. Added morae (a question's
    rise) take the span of the mora they extend.
    """
    timed = [t for t in timeline.morae if not t.mora.is_pause and not t.added]
    spoken = [m for m in morae if not m.is_pause]
    if len(timed) != len(spoken):
        return False
    for t, m in zip(timed, spoken):
        t.mora.source_span = m.source_span
    for previous, t in zip(timeline.morae, timeline.morae[1:]):
        if t.added:
            t.mora.source_span = previous.mora.source_span
    return True
