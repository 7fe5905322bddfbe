"""How well text is read as said: mora error rate, sentence accuracy and lip-closure recall and
precision against a corpus of official kana (JSUT basic5000, blender_tests/data/jsut_basic5000).

Notation is normalised before comparing, because the same sound can be written two ways:
  * morae compare as (onset, vowel) as OpenJTalk names them, so ヲ = オ, ヅ = ズ, ヂ = ジ;
  * a long vowel is the same whether written ー or as the vowel repeated (カア = カー), so a vowel
    mora equal to the vowel before it counts as ー; エイ and オウ are not folded: whether they are
    said as one long vowel is exactly what is measured;
  * pauses, punctuation and the corpus's prosody marks (^ $ [ ] # ? _) are not morae; but the
    pause mark _ stays a pause (、), so a ン before it is not scored as closing the lips for an m
    after the pause (一難、またまた: the ン is said before the pause, not as [m]).
"""
import difflib
import re
from collections import Counter
from dataclasses import dataclass, field
from typing import List

from .kana import Options
from .morae import segment, texts_to_morae

PROSODY_MARKS = re.compile(r"[\^$\[\]#?]")
PAUSE_MARK = "_"


@dataclass
class Sentence:
    key: str
    text: str
    kana: str


def read_corpus(path, limit=None):
    """Sentences of a TSV corpus (id, text, kana with prosody marks)."""
    out = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            key, text, kana = line.rstrip("\n").split("\t")
            out.append(Sentence(key, text, PROSODY_MARKS.sub("", kana).replace(PAUSE_MARK, "、")))
            if limit and len(out) >= limit:
                break
    return out


def tokens(morae):
    """(token, closes the lips) per sounding mora, with the notation normalised."""
    out, previous = [], None
    for m in morae:
        if m.is_pause:
            continue
        if m.kind == "long" or (m.kind == "vowel" and previous is not None and m.vowel == previous):
            token = m.vowel + ":"
        elif m.kind in ("hatsuon", "sokuon"):
            token = "N" if m.kind == "hatsuon" else "Q"
        else:
            token = m.consonant + m.vowel
        out.append((token, m.bilabial_closure))
        previous = m.vowel
    return out


def levenshtein_alignment(a, b):
    """Levenshtein alignment of two token lists: (distance, pairs of aligned indices)."""
    n, m = len(a), len(b)
    d = [[0] * (m + 1) for _ in range(n + 1)]
    for i in range(n + 1):
        d[i][0] = i
    for j in range(m + 1):
        d[0][j] = j
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            d[i][j] = min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1]))
    pairs, i, j = [], n, m
    while i > 0 and j > 0:
        if d[i][j] == d[i - 1][j - 1] + (a[i - 1] != b[j - 1]):
            pairs.append((i - 1, j - 1))
            i, j = i - 1, j - 1
        elif d[i][j] == d[i - 1][j] + 1:
            i -= 1
        else:
            j -= 1
    return d[n][m], pairs


# What kind of difference a place where the reading and the reference part is, in the order tried
ERROR_KINDS = ("long vowel", "voicing", "particle", "dropped i", "other reading")
PARTICLE_PAIRS = {("ha", "wa"), ("wa", "ha"), ("he", "e"), ("e", "he")}


# a voiced onset and the voiceless ones it voices (ジ is シ's and チ's, ズ ス's and ツ's, ブ ハ's and フ's)
DEVOICED = {"g": ("k",), "gy": ("ky",), "z": ("s", "ts"), "j": ("sh", "ch"), "d": ("t",), "b": ("h", "f", "p"),
            "by": ("hy", "py"), "p": ("h", "f")}


def _voicing_pair(a, b):
    """Whether tokens a and b are one mora said with and without voicing (ca/ga, cha/ja, hi/bi)."""
    def split(t):
        return (t[:-1], t[-1]) if t[-1:] in "aiueo" else (t, "")
    (ca, va), (cb, vb) = split(a), split(b)
    return va == vb and (cb in DEVOICED.get(ca, ()) or ca in DEVOICED.get(cb, ()))


def _held_or_written(a, b):
    """Whether two tokens are a held vowel (e:) and the vowel kana that spell it (i, u)."""
    return (a.endswith(":") and b in ("i", "u")) or (b.endswith(":") and a in ("i", "u"))


def error_kind(ours, reference):
    """The kind of one differing place, from the tokens on either side.
      long vowel: a vowel held (ー) on one side is said as written (イ, ウ) on the other (エーガ/エイガ);
      voicing: the same morae but for voicing (チャワン/ジャワン, ヒ/ビ in compounds);
      particle: は/へ read ハ/ヘ on one side and ワ/エ on the other;
      dropped i: one イ more or less (している シテイル/シテル, the speaker's contraction);
      other reading: anything else (another reading of the kanji: 後 アト/ノチ, 山 ヤマ/サン)."""
    if len(ours) == len(reference) and all(a == b or _held_or_written(a, b) for a, b in zip(ours, reference)):
        return "long vowel"
    if ours != reference and len(ours) == len(reference) \
            and all(a == b or _voicing_pair(a, b) for a, b in zip(ours, reference)):
        return "voicing"
    if len(ours) == len(reference) == 1 and (ours[0], reference[0]) in PARTICLE_PAIRS:
        return "particle"
    if sorted((ours, reference)) == [[], ["i"]]:
        return "dropped i"
    return "other reading"


def error_places(ours, reference):
    """Counter of error_kind over the places where two token lists differ."""
    kinds = Counter()
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, ours, reference, autojunk=False).get_opcodes():
        if op != "equal":
            kinds[error_kind(ours[i1:i2], reference[j1:j2])] += 1
    return kinds


@dataclass
class Score:
    sentences: int = 0
    exact: int = 0
    refused: int = 0
    warned: int = 0
    morae: int = 0
    errors: int = 0
    closures_reference: int = 0
    closures_read: int = 0
    closures_matched: int = 0
    wrong: List[tuple] = field(default_factory=list)
    error_kinds: Counter = field(default_factory=Counter)

    def to_dict(self):
        return {"sentences": self.sentences, "sentence_accuracy": self.exact / max(self.sentences, 1),
                "mora_error_rate": self.errors / max(self.morae, 1), "refused": self.refused,
                "sentences_with_warnings": self.warned,
                "closure_recall": self.closures_matched / max(self.closures_reference, 1),
                "closure_precision": self.closures_matched / max(self.closures_read, 1)}


def score(sentences, options=None):
    """Read every sentence in one batch and compare it with its reference kana."""
    return score_readings(sentences, texts_to_morae([s.text for s in sentences], options or Options()))


def score_readings(sentences, read):
    """Compare readings made elsewhere, (morae, warnings) per sentence, with the reference kana."""
    result = Score()
    for sentence, (morae, warnings) in zip(sentences, read):
        ours = tokens(morae)
        reference = tokens(segment(sentence.kana, strict=False))
        distance, pairs = levenshtein_alignment([t for t, _ in ours], [t for t, _ in reference])
        result.sentences += 1
        result.warned += bool(warnings)
        result.morae += len(reference)
        result.errors += distance
        result.exact += distance == 0
        result.closures_reference += sum(c for _, c in reference)
        result.closures_read += sum(c for _, c in ours)
        result.closures_matched += sum(ours[i][1] and reference[j][1] for i, j in pairs)
        if distance:
            result.error_kinds.update(error_places([t for t, _ in ours], [t for t, _ in reference]))
            result.wrong.append((sentence.key, sentence.text, "".join(m.text for m in morae if not m.is_pause),
                                 sentence.kana))
    return result
