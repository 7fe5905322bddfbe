"""Text to katakana: romaji (Hepburn and kunrei), hiragana, and kanji through MeCab readings.

Every katakana character that comes out remembers which characters of the input it came from
(``Reading.spans``), so a mora can point back at the word the user typed. Punctuation and any
character this module does not read are passed through unchanged; ``morae.segment`` decides
what they mean (a pause, or an error that names the character and its position).

MeCab is started for kanji, and for hiragana that may hold a particle or a spelled-out long vowel
(kana alone never needs it: without MeCab they are read as written); romaji and katakana are read
here in Python, as written: the user chose that spelling. Kanji are read as said (the dictionary's pronunciation:
映像 エーゾー, the particle は ワ) unless ``spelling`` asks for the kana as written (エイゾウ);
word_readings.py corrects MeCab's words first (numerals with counters, rendaku, context readings).
Numbers, capital letters and symbols are read aloud (numbers.py). A word no dictionary knows
falls back to another dictionary, then to per-kanji readings, then to a pause, each time with a
warning naming the word and its position; ``strict`` makes those warnings errors.
"""
import unicodedata
from dataclasses import dataclass, field
from typing import List, Tuple

from ..errors import HyojoError
from . import dictionary as dictionaries
from . import numbers, word_readings
from .kana_chart import is_kanji

VOWELS = "aiueo"
VOWEL_KANA = {"a": "ア", "i": "イ", "u": "ウ", "e": "エ", "o": "オ"}
MACRONS = {"ā": "a", "ī": "i", "ū": "u", "ē": "e", "ō": "o",
           "â": "a", "î": "i", "û": "u", "ê": "e", "ô": "o"}


def _syllables():
    """Romaji syllable -> katakana, Hepburn and kunrei (Nihon-shiki) spellings together."""
    table = dict(VOWEL_KANA)
    rows = {"k": "カキクケコ", "g": "ガギグゲゴ", "s": "サシスセソ", "z": "ザジズゼゾ", "t": "タチツテト",
            "d": "ダヂヅデド", "n": "ナニヌネノ", "h": "ハヒフヘホ", "b": "バビブベボ", "p": "パピプペポ",
            "m": "マミムメモ", "r": "ラリルレロ"}
    for c, kana in rows.items():
        for v, k in zip("aiueo", kana):
            table[c + v] = k
    for c, i_kana in (("k", "キ"), ("g", "ギ"), ("s", "シ"), ("z", "ジ"), ("t", "チ"), ("c", "チ"), ("d", "ヂ"),
                      ("n", "ニ"), ("h", "ヒ"), ("b", "ビ"), ("p", "ピ"), ("m", "ミ"), ("r", "リ")):
        # kunrei sya/tya/zya, and IME cya
        for v, small in (("a", "ャ"), ("u", "ュ"), ("o", "ョ"), ("e", "ェ")):
            table[c + "y" + v] = i_kana + small
    for c, i_kana in (("sh", "シ"), ("ch", "チ"), ("j", "ジ"), ("jy", "ジ")):
        for v, small in (("a", "ャ"), ("u", "ュ"), ("o", "ョ"), ("e", "ェ")):
            table[c + v] = i_kana + small
    table.update({"shi": "シ", "chi": "チ", "tsu": "ツ", "ji": "ジ", "jyi": "ジ", "fu": "フ", "hu": "フ",
                  "ya": "ヤ", "yu": "ユ", "yo": "ヨ", "ye": "イェ", "wa": "ワ", "wo": "ヲ", "wi": "ウィ", "we": "ウェ",
                  "fa": "ファ", "fi": "フィ", "fe": "フェ", "fo": "フォ", "fyu": "フュ",
                  "va": "ヴァ", "vi": "ヴィ", "vu": "ヴ", "ve": "ヴェ", "vo": "ヴォ",
                  "tsa": "ツァ", "tsi": "ツィ", "tse": "ツェ", "tso": "ツォ",
                  "thi": "ティ", "thu": "テュ", "dhi": "ディ", "dhu": "デュ", "twu": "トゥ", "dwu": "ドゥ",
                  "kwa": "クァ", "gwa": "グァ"})
    return table


SYLLABLES = _syllables()
LONGEST_SYLLABLE = max(len(k) for k in SYLLABLES)


@dataclass
class ReadingWarning:
    """A word read by a fallback (or skipped): what, where in the text, and how it was read."""
    word: str
    start: int
    end: int
    message: str

    def __str__(self):
        return "%r at position %d: %s" % (self.word, self.start, self.message)

    def to_dict(self):
        return {"word": self.word, "start": self.start, "end": self.end, "message": self.message}


@dataclass
class Reading:
    """Katakana (plus pass-through characters) and, per character, the (start, end) it came from."""
    kana: str = ""
    spans: List[Tuple[int, int]] = field(default_factory=list)
    warnings: List[ReadingWarning] = field(default_factory=list)

    def add(self, kana, start, end):
        self.kana += kana
        self.spans.extend([(start, end)] * len(kana))


def is_kana(ch):
    # not ゛゜ (309B/C) or the separators ゠・ (30A0/30FB): those are not read
    return "\u3041" <= ch <= "\u3096" or "\u309d" <= ch <= "\u309f" or ("\u30a1" <= ch <= "\u30ff" and ch != "・")


def is_romaji_letter(ch):
    return ("a" <= ch <= "z") or ("A" <= ch <= "Z") or ch.lower() in MACRONS


def to_katakana(text):
    """Hiragana -> katakana, character for character; everything else unchanged."""
    out = []
    for ch in text:
        o = ord(ch)
        out.append(chr(o + 0x60) if 0x3041 <= o <= 0x3096 or ch in "ゝゞ" else ch)
    return "".join(out)


def _normalize(text):
    """Full-width ASCII and half-width katakana to their usual forms, and combining (han)dakuten
    merged into the kana before them; returns (string, span of each character)."""
    chars, spans = [], []
    for i, ch in enumerate(text):
        if "\uff00" <= ch <= "\uffef":
            ch = unicodedata.normalize("NFKC", ch)
        if ch in ("\u3099", "\u309a") and chars:
            merged = unicodedata.normalize("NFC", chars[-1] + ch)
            if len(merged) == 1:
                chars[-1] = merged
                spans[-1] = (spans[-1][0], i + 1)
                continue
        for c in ch:
            chars.append(c)
            spans.append((i, i + 1))
    return "".join(chars), spans


def romaji_to_katakana(text):
    """Romaji (Hepburn or kunrei, any case) -> katakana; non-romaji characters are passed through."""
    return read_text(text, options=Options(strict=True)).kana


def _read_romaji(run, spans, out, whole):
    """Append the katakana for one run of romaji; ``spans`` are its characters' places in ``whole``."""
    plain = "".join(MACRONS.get(c, c) for c in run.lower())
    n = len(plain)

    def add(kana, a, b):
        out.add(kana, spans[a][0], spans[b - 1][1])

    i = 0
    while i < n:
        c = plain[i]
        # a space sentinel, because "" would be found in every string below
        nxt = plain[i + 1] if i + 1 < n else " "
        after = plain[i + 2] if i + 2 < n else " "
        if c == "'":
            i += 1
            continue
        if c == "-":
            # IME style ra-men = ラーメン; after n it only separates (Hepburn shin-ya).
            if out.kana and out.kana[-1] not in "ンッ":
                add("ー", i, i + 1)
            i += 1
            continue
        if c == "n" and not (nxt in VOWELS or (nxt == "y" and after in VOWELS)):
            # ん before a consonant or at the end; n' and IME nn take both letters, but in
            # onna (お+ん+な) the second n starts the next syllable.
            width = 2 if nxt == "'" or (nxt == "n" and after not in VOWELS + "y") else 1
            add("ン", i, i + width)
            i += width
            continue
        if c == "m" and nxt in ("b", "p", "m"):
            add("ン", i, i + 1)  # traditional Hepburn shimbun, sampo
            i += 1
            continue
        if c not in VOWELS + "n" and (c == nxt or (c == "t" and plain[i + 1:i + 3] == "ch")):
            add("ッ", i, i + 1)  # kitte, matcha
            i += 1
            continue
        if c == "h" and i > 0 and plain[i - 1] == "o" and nxt not in VOWELS + "y":
            add("ー", i, i + 1)  # passport Hepburn Ohno
            i += 1
            continue
        for width in range(min(LONGEST_SYLLABLE, n - i), 0, -1):
            kana = SYLLABLES.get(plain[i:i + width])
            if kana:
                break
        else:
            raise HyojoError("cannot read the romaji %r at position %d of %r (write it in kana, or use "
                             "Hepburn/kunrei spellings such as shi/si, tsu/tu, n')"
                             % (whole[spans[i][0]:spans[min(i + 3, n) - 1][1]], spans[i][0], whole))
        add(kana, i, i + width)
        if run[i + width - 1].lower() in MACRONS:
            add("ー", i + width - 1, i + width)
        i += width


def _merge_reading(reading, pronunciation):
    """Spelling mode: the kana as written, but the pronunciation where that differs by more than
    long marks: 映像 エイゾウ/エイゾー stays エイゾウ (vowels e i o u, as the kana are written),
    while the particles は/へ/を are pronounced ワ/エ/オ."""
    if not pronunciation or len(pronunciation) != len(reading):
        return reading or pronunciation
    return "".join(r if p == "ー" and r in "アイウエオ" else p for r, p in zip(reading, pronunciation))


@dataclass
class Options:
    """How to read: spelled or said, which MeCab dictionary, and whether fallbacks are errors."""
    spelling: bool = False
    dictionary: str = None
    strict: bool = False
    mecab: str = None


class _Plan:
    """One text on its way to katakana: its normalized form, the pieces read so far, the kanji runs
    waiting for MeCab, and the warnings."""

    def __init__(self, text, options):
        self.text, self.options = text, options
        self.norm, self.spans = _normalize(text)
        self.pieces = {}   # start index in norm -> (Reading, end index in norm)
        self.kanji_runs = []  # (start, run, spans)
        # kana that may hold the particles は へ (キツネは) or a long vowel spelled out in hiragana
        # (そう): MeCab tells the particle from the syllable (はな) and ソー from オモウ; only those
        # readings are taken, the rest stays as the user spelled it
        self.particle_runs = []
        # numbers read here, by where they start and end in norm: MeCab is shown them beside a run
        # for context (５階へは: へ is a particle after 階; alone, へは is not parsed so)
        self.numbers_from, self.numbers_to = {}, {}
        self.warnings = []

    def warn(self, a, b, message):
        """A fallback for text[a:b]: an error when strict, else a warning kept with the reading."""
        warning = ReadingWarning(self.text[a:b], a, b, message)
        if self.options.strict:
            raise HyojoError("%r at position %d of %r: %s; write that word in kana, or read without strict "
                             "mode for a fallback" % (warning.word, a, self.text, message.split(";")[0]))
        self.warnings.append(warning)

    def kana(self, spelled):
        return spelled if self.options.spelling else numbers.said(spelled)


def _plan_text(text, options):
    """Read everything but kanji runs (kana, romaji, numbers, letters, symbols) into pieces."""
    plan = _Plan(text, options)
    norm, spans, n = plan.norm, plan.spans, len(plan.norm)
    i = 0
    while i < n:
        c = norm[i]
        if is_kana(c) or is_kanji(c):
            j = i
            while j < n and (is_kana(norm[j]) or is_kanji(norm[j])):
                j += 1
            if any(is_kanji(ch) for ch in norm[i:j]):
                plan.kanji_runs.append((i, norm[i:j], spans[i:j]))
            elif not options.spelling and (_may_hold_particle(norm, i, j) or _has_long_vowel_spelling(norm[i:j])):
                plan.particle_runs.append((i, norm[i:j], spans[i:j]))
            elif not options.spelling and (said := katakana_as_said(norm[i:j])) != norm[i:j]:
                piece = Reading()
                for c, span in zip(to_katakana(said), spans[i:j]):
                    piece.add(c, *span)
                plan.pieces[i] = (piece, j)
            i = j
        elif "0" <= c <= "9" and numbers.read_phone_number(norm, i):
            spelled, j = numbers.read_phone_number(norm, i)
            i = _add_number(plan, i, j, spelled)
        elif "0" <= c <= "9":
            spelled, j = numbers.read_arabic(norm, i, after_month=norm[:i].endswith("月"))
            if j < n - 1 and norm[j] in "~〜" and "0" <= norm[j + 1] <= "9":
                spelled, j = spelled + "カラ", j + 1  # 3～5: "three to five"
            i = _add_number(plan, i, j, spelled)
        elif is_romaji_letter(c):
            j = i
            while j < n and (is_romaji_letter(norm[j]) or norm[j] in "'-"):
                j += 1
            i = _add_piece(plan, i, j, None, _read_latin(plan, i, j))
        elif c == "-" and i > 0 and not ("\u30a1" <= norm[i - 1] <= "\u30fa"):
            # 応力-ひずみ, において-鼓索: a hyphen between words; only after katakana is it a long vowel
            i = _add_piece(plan, i, i + 1, " ")
        elif c in numbers.SYMBOLS:
            i = _add_piece(plan, i, i + 1, plan.kana(numbers.SYMBOLS[c]))
        else:
            i += 1
    return plan


def _has_long_vowel_spelling(run):
    """Hiragana where a vowel may be written for a long one (そう, どう, とうきょう)."""
    return any(c in "うい" and k > 0 for k, c in enumerate(run)) and any("\u3041" <= c <= "\u3096" for c in run)


def _only_longer(written, said):
    """Whether the pronunciation only holds vowels the kana spell out (ソウ -> ソー)."""
    return len(written) == len(said) and "ー" in said and all(
        w == s or (s == "ー" and w in "ウイオエ") for w, s in zip(written, said))


def _ends_in_particle(written, said):
    """Whether the pronunciation only says a final は/へ as the particle, ワ/エ: conjunctions and
    adverbs that end in one (あるいは アルイワ, もしくは, または, では)."""
    return len(written) == len(said) > 1 and written[:-1] == said[:-1] and (written[-1], said[-1]) in (
        ("ハ", "ワ"), ("ヘ", "エ"))


def _may_hold_particle(norm, i, j):
    """Whether kana norm[i:j] may hold the particle は or へ: one follows a word, so a は that
    starts the text or a phrase (は alone, はな) is a syllable."""
    if any(p in norm[i + 1:j] for p in "はへ"):
        return True
    return norm[i] in "はへ" and i > 0 and norm[i - 1] not in " \u3000\t\n、。,.!?「『（("


def _add_number(plan, i, j, spelled):
    plan.numbers_from[i] = plan.numbers_to[j] = plan.norm[i:j]
    return _add_piece(plan, i, j, plan.kana(spelled))


def _add_piece(plan, i, j, kana, piece=None):
    if piece is None:
        piece = Reading()
        piece.add(kana, plan.spans[i][0], plan.spans[j - 1][1])
    plan.pieces[i] = (piece, j)
    return j


def _read_latin(plan, i, j):
    """A run of Latin letters: capitals (DNA, NHK) are spelled out letter by letter, other runs are
    romaji; a run that is not romaji (iPhone) is spelled out too, with a warning."""
    run, spans = plan.norm[i:j], plan.spans[i:j]
    letters = [c for c in run if c.isalpha()]
    piece = Reading()
    if letters and all("A" <= c <= "Z" for c in letters):
        for c, (a, b) in zip(run, spans):
            if c in numbers.LETTERS:
                piece.add(numbers.LETTERS[c], a, b)
        return piece
    try:
        _read_romaji(run, spans, piece, plan.text)
    except HyojoError as error:
        a, b = spans[0][0], spans[-1][1]
        plan.warn(a, b, "not romaji (%s); spelled out letter by letter" % str(error).split(" (")[0])
        piece = Reading()
        for c, (x, y) in zip(run, spans):
            if c.upper() in numbers.LETTERS:
                piece.add(numbers.LETTERS[c.upper()], x, y)
    return piece


def _join_unknown(words):
    """Neighbouring words without a reading become one (去 々 -> 去々), so a fallback reads them
    together and 々 can repeat the kanji before it."""
    out = []
    for word in words:
        if out and not word.spelled and not out[-1].spelled and not _all_kana(word.surface) \
                and not _all_kana(out[-1].surface):
            out[-1] = dictionaries.Word(out[-1].surface + word.surface, "", "", out[-1].pos)
        else:
            out.append(word)
    return out


# kana of the o row (and ョ ォ), after which a written ウ holds the vowel; of the e row, after which
# a written イ is held or not as the dictionary says
O_ROW = frozenset("オコゴソゾトドノホボポモヨロヲョォ")
E_ROW = frozenset("エケゲセゼテデネヘベペメレェ")
SMALL_KANA = frozenset("ァィゥェォャュョヮ")


def is_katakana_word(text):
    return bool(text) and all("\u30a1" <= c <= "\u30fa" or c == "ー" for c in text)


def katakana_as_said(written, said=""):
    """A word written in katakana is said as written (ヴァ stays ヴァ, where UniDic says バ), but for ウ
    after an o-row kana, which holds the vowel (ガチョウ ガチョー, シンジョウ; not ウェ), and イ after an
    e-row kana, held where the dictionary's pronunciation holds it (クラスメイト クラスメート, but グレイ)."""
    out = []
    for k, c in enumerate(written):
        before, after = written[k - 1:k], written[k + 1:k + 2]  # '' at the ends, in no set
        if c == "ウ" and before in O_ROW and after not in SMALL_KANA:
            c = "ー"
        elif c == "イ" and before in E_ROW and len(said) == len(written) and said[k] == "ー":
            c = "ー"
        out.append(c)
    return "".join(out)


def _word_kana(word, spelling):
    if spelling:
        return _merge_reading(word.spelled, word.said)
    if is_katakana_word(word.surface) and word.surface not in word_readings.SAID_AS:
        return katakana_as_said(word.surface, word.said)
    return word_readings.SAID_AS.get(word.surface, word.said)


def _fallback_readings(surfaces, main, options):
    """Readings for words the main dictionary does not know: surface -> (kana, warning text).
    Other installed dictionaries first (one MeCab call each), then KANJIDIC kanji by kanji."""
    found = {}
    left = sorted(set(surfaces))
    for other in dictionaries.installed_dictionaries():
        if not left or other == main:
            continue
        results = dictionaries.run(left, other, options.mecab)
        for surface, words in zip(left, results):
            kana = "".join(_word_kana(w, options.spelling) if w.spelled else to_katakana(w.surface)
                           for w in words)
            if words and all(w.spelled or _all_kana(w.surface) for w in words) and _all_kana(kana):
                found[surface] = (kana, "not in %s; read as %s from %s" % (
                    main.name if main else "the dictionary", kana, other.name))
        left = [s for s in left if s not in found]
    table = dictionaries.kanji_readings()
    for surface in left:
        kana, previous = "", ""
        for c in surface:
            reading = previous if c in "々〻" else table.get(c, "") or (to_katakana(c) if is_kana(c) else "")
            if not reading:
                break
            kana, previous = kana + reading, reading
        else:
            kana = kana if options.spelling else numbers.said(kana)  # KANJIDIC spells: 逓騎 テイキ, said テーキ
            found[surface] = (kana, "in no dictionary; read kanji by kanji as %s (KANJIDIC); write it in kana "
                                    "if that is wrong" % kana)
    return found


def _all_kana(text):
    return all(is_kana(c) for c in text)


def _read_kanji_runs(plans, options):
    """Read the kanji runs (and kana runs with particles) of every plan with one MeCab call, plus
    one per fallback dictionary."""
    runs = [(plan, run, False) for plan in plans for run in plan.kanji_runs]
    runs += [(plan, run, True) for plan in plans for run in plan.particle_runs]
    if not runs:
        return
    main = dictionaries.choose(options.dictionary)
    try:
        results = _run_in_context(runs, main, options)
    except HyojoError:
        if any(not particles for _, _, particles in runs):
            raise
        return  # kana alone never needs MeCab: without it they are read as written
    results = [word_readings.merge_numerals(words, main) for words in results]
    for words in results:
        for w in words:
            if w.spelled and not _all_kana(w.spelled):
                w.spelled = w.said = ""  # IPAdic "reads" 々 as 々: that is no reading
    results = [_join_unknown(words) for words in results]
    unknown = [w.surface for words in results for w in words if not w.spelled and not _all_kana(w.surface)]
    fallback = _fallback_readings(unknown, main, options) if unknown else {}
    for (plan, (start, norm, _), _), words in zip(runs, results):
        word_readings.correct(words, ends_phrase=_ends_phrase(plan.norm, start + len(norm)))
    for (plan, (start, norm, spans), particles), words in zip(runs, results):
        if particles:
            words = [w if w.pos.startswith("助詞") or _only_longer(to_katakana(w.surface), w.said)
                     or _ends_in_particle(to_katakana(w.surface), w.said) or w.surface in word_readings.SAID_AS
                     else dictionaries.Word(w.surface, "", "", w.pos) for w in words]
        plan.pieces[start] = (_assemble_run(plan, norm, spans, words, fallback), start + len(norm))


PHRASE_ENDS = " \u3000\t\n、。，．,.!?！？「」『』（）()…"


def _ends_phrase(norm, end):
    """Whether a run ending at norm[end] closes a phrase (punctuation, a space, or the end)."""
    return end >= len(norm) or norm[end] in PHRASE_ENDS


def _run_in_context(runs, main, options):
    """MeCab's words for each run, read with the numbers beside it (５階へは, 選ぶべきはただ１つ) so the
    run's first and last words are parsed as in the sentence; the numbers' own words are dropped.
    A run whose edge MeCab joins to a number's word is read again alone."""
    contexts = [(plan.numbers_to.get(start, ""), plan.numbers_from.get(start + len(norm), ""))
                for plan, (start, norm, _), _ in runs]
    results = dictionaries.run([left + norm + right for ((_, (_, norm, _), _), (left, right)) in zip(runs, contexts)],
                               main, options.mecab)
    alone = []
    for k, ((left, right), words) in enumerate(zip(contexts, results)):
        trimmed = _trim_context(words, len(left), len(right))
        if trimmed is None:
            alone.append(k)
        else:
            results[k] = trimmed
    if alone:
        for k, words in zip(alone, dictionaries.run([runs[k][1][1] for k in alone], main, options.mecab)):
            results[k] = words
    return results


def _trim_context(words, left, right):
    """words without those covering the first ``left`` and last ``right`` characters; None when a
    word straddles either edge."""
    total = sum(len(w.surface) for w in words)
    out, at = [], 0
    for w in words:
        a, at = at, at + len(w.surface)
        if a < left < at or a < total - right < at:
            return None
        if a >= left and at <= total - right:
            out.append(w)
    return out


def _assemble_run(plan, norm, spans, words, fallback):
    """One kanji run's Reading from its MeCab words; spans point at each word in the text."""
    piece, pos = Reading(), 0
    for word in words:
        at = norm.find(word.surface, pos)
        if at < 0:
            raise HyojoError("MeCab returned the word %r, which is not in %r" % (word.surface, norm))
        a, b = spans[at][0], spans[at + len(word.surface) - 1][1]
        pos = at + len(word.surface)
        if word.spelled:
            kana = _word_kana(word, plan.options.spelling)
            if not all(is_kana(c) for c in kana):
                raise HyojoError("MeCab gave %r as the reading of %r, not kana; its dictionary is not one of "
                                 "%s: %s" % (kana, word.surface, ", ".join(dictionaries.BY_NAME),
                                             dictionaries.INSTALL))
        elif _all_kana(word.surface):
            kana = to_katakana(word.surface)
            if is_katakana_word(word.surface) and not plan.options.spelling:
                kana = katakana_as_said(kana)
        elif word.surface in fallback:
            kana, message = fallback[word.surface]
            plan.warn(a, b, message)
        else:
            plan.warn(a, b, "cannot be read by any installed dictionary or KANJIDIC; skipped as a pause; "
                            "write that word in kana")
            kana = " "
        if len(kana) == len(word.surface) and _all_kana(word.surface):
            # kana written as kana keep one span per character
            for k, (c0, c1) in zip(kana, spans[at:at + len(word.surface)]):
                piece.add(k, c0, c1)
        else:
            piece.add(kana, a, b)
    return piece


def _finish(plan):
    out = Reading(warnings=plan.warnings)
    i, n = 0, len(plan.norm)
    while i < n:
        if i in plan.pieces:
            piece, i = plan.pieces[i]
            out.kana += piece.kana
            out.spans.extend(piece.spans)
        else:
            out.add(to_katakana(plan.norm[i]), *plan.spans[i])
            i += 1
    return out


def read_texts(texts, options=None):
    """Several texts -> one Reading each, with all their kanji read in one MeCab call: batches and
    scripts pay MeCab's start-up once."""
    options = options or Options()
    plans = [_plan_text(text, options) for text in texts]
    _read_kanji_runs(plans, options)
    return [_finish(plan) for plan in plans]


def read_text(text, mecab=None, options=None):
    """Any mix of kana, romaji and kanji (plus punctuation, numbers, symbols) -> Reading in katakana.

    Kanji, with the kana around them (okurigana and particles give MeCab its context), go through
    MeCab; text without kanji never starts it. ``mecab`` overrides the executable for tests or
    unusual installs. Characters that are none of these are passed through for ``morae.segment``.
    """
    options = options or Options()
    if mecab is not None:
        options = Options(options.spelling, options.dictionary, options.strict, mecab)
    return read_texts([text], options)[0]
