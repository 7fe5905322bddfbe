"""Kana to morae as data: onset, vowel, kind and the lip flags an animator keys from.

A mora is the beat of Japanese speech (カ, キャ, ン, ッ, ー each take one). Onsets are named as
OpenJTalk and VOICEVOX name them (sh, ch, ts, j, f, ky, ...), so morae read from text and
morae imported from a synthesizer compare equal.
"""
import unicodedata
from dataclasses import dataclass
from typing import List, Optional, Tuple

from ..errors import HyojoError
from .kana import Options, Reading, ReadingWarning, read_texts, to_katakana
from .kana_chart import KANA, SMALL_VOWEL, SMALL_Y

KINDS = ("vowel", "cv", "hatsuon", "sokuon", "long", "pause")
# Lips close for m, b, p. ヴ is counted too: most speakers say it as [b], and a [v] still
# brings the lower lip to the teeth, which reads as a closure on a face.
BILABIAL = ("m", "b", "p", "v")
SHORT_PAUSE, LONG_PAUSE, WORD_GAP = "、", "。", " "
PAUSES = {"、": SHORT_PAUSE, ",": SHORT_PAUSE, "，": SHORT_PAUSE, ";": SHORT_PAUSE, ":": SHORT_PAUSE,
          "。": LONG_PAUSE, ".": LONG_PAUSE, "．": LONG_PAUSE, "!": LONG_PAUSE, "！": LONG_PAUSE,
          "?": LONG_PAUSE, "？": LONG_PAUSE, "…": LONG_PAUSE, "‥": LONG_PAUSE,
          " ": WORD_GAP, "\u3000": WORD_GAP, "\t": WORD_GAP, "\n": LONG_PAUSE, "\r": WORD_GAP}
PAUSE_STRENGTH = {WORD_GAP: 0, SHORT_PAUSE: 1, LONG_PAUSE: 2}
# Brackets and quotes are not spoken; they are skipped rather than refused. ・ joins the parts of
# a name (アイリーン・ペパーバーグ) without a pause, so ン still closes the lips before ペ.
SILENT = "「」『』（）()[]{}“”‘’\"'〈〉《》【】〔〕・"
LONG_MARKS = "ー〜～~-"  # ～ arrives as ~ after width normalization; - is a hurried ー


@dataclass
class Mora:
    """One mora. ``consonant`` is the romaji onset ('' for none); ``vowel`` is a/i/u/e/o, or None
    for ン, ッ and pauses; a 'long' mora (ー) repeats the vowel before it. ``source_span`` is
    (start, end) in the text it was read from."""
    text: str
    consonant: str
    vowel: Optional[str]
    kind: str
    bilabial_closure: bool = False
    rounded: bool = False
    source_span: Tuple[int, int] = (0, 0)

    @property
    def rounded_vowel(self):
        """u and o: the vowels said with some lip rounding, apart from the onset's."""
        return self.vowel in ("u", "o")

    @property
    def is_pause(self):
        return self.kind == "pause"

    def to_dict(self):
        return {"text": self.text, "kind": self.kind, "consonant": self.consonant, "vowel": self.vowel,
                "bilabial_closure": self.bilabial_closure, "rounded": self.rounded,
                "source_span": list(self.source_span)}


def _onset_flags(consonant):
    bilabial = consonant[:1] in BILABIAL
    rounded = consonant[:1] in ("w", "f") or consonant.endswith("w")
    return bilabial, rounded


def make_mora(text, consonant, vowel, kind, span=(0, 0)):
    """A Mora with the flags its own onset implies (context flags come from ``mark_context``)."""
    if kind not in KINDS:
        raise HyojoError("mora kind %r is not one of %s" % (kind, ", ".join(KINDS)))
    bilabial, rounded = _onset_flags(consonant)
    return Mora(text, consonant, vowel, kind, bilabial, rounded, tuple(span))


def _youon(consonant):
    # シャ チャ ジャ keep their onset; キャ -> ky, ニャ -> ny, テュ -> ty
    return consonant if consonant in ("sh", "ch", "j") else consonant + "y"


def _combine_small(prev, small, vowel):
    """(consonant, kind) for a kana + small ァィゥェォャュョ, or None when they do not join."""
    c, v = prev.consonant, prev.vowel
    if prev.kind not in ("vowel", "cv"):
        return None
    if small in SMALL_Y:
        if v == "i" and c != "" or prev.text in ("テ", "デ", "フ", "ヴ"):
            return _youon(c)
        return None
    if vowel == v:
        return None  # カァ is a drawn-out カ: a long mora, not a new onset
    if c == "" and v == "i":
        return "y"  # イェ
    if c == "" and v == "u":
        return "w"  # ウィ ウェ ウォ
    if c in ("k", "g") and v == "u":
        return c + "w"  # クァ グァ
    if c == "" or c == "w":
        return None
    if v == "i" and c not in ("sh", "ch", "j"):
        return _youon(c)  # キェ ニェ
    return c  # ファ ティ トゥ ヴァ シェ ツァ スィ


def mark_context(morae):
    """Set the flags that depend on the next mora: ン and ッ close the lips before m/b/p."""
    for k, mora in enumerate(morae):
        if mora.kind in ("hatsuon", "sokuon"):
            nxt = morae[k + 1] if k + 1 < len(morae) else None
            mora.bilabial_closure = bool(nxt and nxt.kind == "cv" and nxt.consonant[:1] in BILABIAL)
    return morae


def segment(kana, spans=None, source=None, strict=True, warnings=None):
    """Kana (katakana or hiragana) with pause punctuation -> list of Mora.

    ``spans`` gives each character's (start, end) in ``source`` (defaults: the kana itself).
    Runs of pause characters become one pause mora, the strongest of them: 。.!?… and newlines
    are long pauses, 、,;: short ones, spaces word gaps. Brackets, quotes and ・ are skipped.
    A character that cannot be said is an error naming it, or, unless ``strict``, a word gap
    with a ReadingWarning appended to ``warnings``.
    """
    if isinstance(kana, Reading):
        kana, spans = kana.kana, kana.spans
    kana = to_katakana(kana)
    if spans is None:
        spans = [(i, i + 1) for i in range(len(kana))]
    source = kana if source is None else source
    morae: List[Mora] = []
    for k, ch in enumerate(kana):
        try:
            _segment_char(morae, ch, spans[k], source)
        except HyojoError as error:
            if strict:
                raise
            a, b = spans[k]
            if warnings is not None:
                warnings.append(ReadingWarning(source[a:b], a, b, str(error).split(" at position")[0]
                                               + "; skipped as a pause"))
            _segment_char(morae, WORD_GAP, spans[k], source)
    return mark_context(morae)


def _segment_char(morae, ch, span, source):
    """Add the mora (or pause, or nothing) that one character of kana makes to ``morae``."""
    prev = morae[-1] if morae else None
    where = "at position %d of %r" % (span[0], source)
    if ch in PAUSES:
        pause = PAUSES[ch]
        if prev and prev.is_pause:
            if PAUSE_STRENGTH[pause] > PAUSE_STRENGTH[prev.text]:
                prev.text = pause
            prev.source_span = (prev.source_span[0], span[1])
        else:
            morae.append(make_mora(pause, "", None, "pause", span))
    elif ch in SILENT:
        return
    elif ch in KANA:
        c, v = KANA[ch]
        morae.append(make_mora(ch, c, v, "vowel" if c == "" else "cv", span))
    elif ch == "ン":
        morae.append(make_mora(ch, "", None, "hatsuon", span))
    elif ch == "ッ":
        morae.append(make_mora(ch, "", None, "sokuon", span))
    elif ch in SMALL_Y or ch in SMALL_VOWEL:
        _add_small(morae, prev, ch, span)
    elif ch in LONG_MARKS:
        if not prev or prev.is_pause:
            raise HyojoError("the long vowel mark %r %s follows no vowel" % (ch, where))
        morae.append(make_mora("ー", "", prev.vowel, "long", span))
    elif ch in "ヽヾ":
        # iteration marks repeat the kana before them (ヾ voiced)
        if not prev or prev.kind not in ("vowel", "cv"):
            raise HyojoError("the iteration mark %r %s repeats no kana" % (ch, where))
        base = prev.text[0]
        if ch == "ヾ":
            base = unicodedata.normalize("NFC", base + "\u3099")
        if base not in KANA:
            raise HyojoError("the iteration mark %r %s cannot repeat %r" % (ch, where, prev.text))
        c, v = KANA[base]
        morae.append(make_mora(base, c, v, "vowel" if c == "" else "cv", span))
    else:
        what = "digit" if ch.isdigit() else "character"
        hint = "write numbers in kana" if ch.isdigit() else "use kana, kanji, romaji or 、。,.!? and spaces"
        raise HyojoError("unknown %s %r %s; %s" % (what, ch, where, hint))


def _add_small(morae, prev, ch, span):
    """A small kana: joins the mora before it (キャ ファ), lengthens it (カァ), or stands alone."""
    vowel = SMALL_Y.get(ch) or SMALL_VOWEL[ch]
    joined = _combine_small(prev, ch, vowel) if prev else None
    if joined is not None:
        bilabial, rounded = _onset_flags(joined)
        prev.text += ch
        prev.consonant, prev.vowel, prev.kind = joined, vowel, "cv" if joined else "vowel"
        prev.bilabial_closure, prev.rounded = bilabial, rounded
        prev.source_span = (prev.source_span[0], span[1])
    elif prev and prev.vowel == vowel and not prev.is_pause:
        morae.append(make_mora(ch, "", vowel, "long", span))
    else:
        # a stray small kana is said as its full-size self
        morae.append(make_mora(ch, "y" if ch in SMALL_Y else "", vowel, "cv" if ch in SMALL_Y else "vowel", span))


def texts_to_morae(texts, options=None, keep_edge_pauses=False):
    """Several texts -> per text (list of Mora, list of ReadingWarning); all their kanji are read
    in one MeCab call, which is what makes batches and scripts fast."""
    options = options or Options()
    for text in texts:
        if not isinstance(text, str):
            raise HyojoError("the text to read must be a string, got %s" % type(text).__name__)
    out = []
    for text, reading in zip(texts, read_texts(texts, options)):
        warnings = list(reading.warnings)
        morae = segment(reading, source=text, strict=options.strict, warnings=warnings)
        if not keep_edge_pauses:
            while morae and morae[0].is_pause:
                morae.pop(0)
            while morae and morae[-1].is_pause:
                morae.pop()
        out.append((morae, warnings))
    return out


def text_to_morae(text, mecab=None, keep_edge_pauses=False, spelling=False, dictionary=None, strict=False,
                  warnings=None):
    """Any Japanese text (kana, romaji, or kanji read by MeCab) -> list of Mora with spans into ``text``.

    Kanji are read as said unless ``spelling`` (the kana as written, as the paper spells its words);
    ``dictionary`` names the MeCab dictionary (default: the best installed). Words that need a
    fallback reading are appended to ``warnings`` (a list) as ReadingWarning, or raise with ``strict``.
    Leading and trailing pauses are dropped unless ``keep_edge_pauses``: silence before the first
    and after the last mora is the caller's to place.
    """
    if not isinstance(text, str):
        raise HyojoError("the text to read must be a string, got %s" % type(text).__name__)
    options = Options(spelling, dictionary, strict, mecab)
    ((morae, found),) = texts_to_morae([text], options, keep_edge_pauses)
    if warnings is not None:
        warnings.extend(found)
    return morae


def vowels(morae):
    """The vowel of each sounding mora (long morae repeat theirs; ン, ッ and pauses have none)."""
    return [m.vowel for m in morae if m.vowel]


def kana_for(consonant, vowel):
    """Katakana for an onset and vowel as OpenJTalk names them (k+a -> カ, ky+o -> キョ, t+i -> ティ),
    used by label importers that have phonemes but no kana."""
    return _REVERSE.get((consonant, vowel))


# The spellings loan words use for onsets Japanese kana lack (and the youon), in preference order.
LOAN_SPELLINGS = ("ティ ディ トゥ ドゥ テュ デュ スィ ズィ ファ フィ フェ フォ フュ ヴァ ヴィ ヴェ ヴォ ヴュ ウィ ウェ ウォ "
                  "イェ シェ ジェ チェ ツァ ツィ ツェ ツォ クァ グァ キェ ギェ ニェ ヒェ ビェ ピェ ミェ リェ").split()


def _reverse_table():
    table = {}
    for ch, cv in KANA.items():
        if ch not in "ヰヱヲヂヅヵヶヮ":
            table.setdefault(cv, ch)
    youon = [base + small for base in "キギシジチヂニヒビピミリ" for small in SMALL_Y]
    for spelling in youon + LOAN_SPELLINGS:
        (m,) = segment(spelling)
        table.setdefault((m.consonant, m.vowel), spelling)
    return table


_REVERSE = _reverse_table()
