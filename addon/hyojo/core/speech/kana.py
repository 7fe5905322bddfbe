"""Text to katakana: romaji (Hepburn and kunrei), hiragana, and kanji through MeCab readings.

Every katakana character that comes out remembers which characters of the input it came from
(``Reading.spans``), so a mora can point back at the word the user typed. Punctuation and any
character this module does not read are passed through unchanged; ``morae.segment`` decides
what they mean (a pause, or an error that names the character and its position).

MeCab is only started when the text holds kanji; kana and romaji are read here in Python.
"""
import subprocess
import unicodedata
from dataclasses import dataclass, field
from typing import List, Tuple

from ..errors import HyojoError

MECAB = "mecab"
INSTALL_MECAB = ("install the Debian packages `mecab` and `mecab-ipadic-utf8` "
                 "(sudo apt-get install mecab mecab-ipadic-utf8), or write the text in kana")

VOWELS = "aiueo"
VOWEL_KANA = {"a": "ア", "i": "イ", "u": "ウ", "e": "エ", "o": "オ"}
MACRONS = {"ā": "a", "ī": "i", "ū": "u", "ē": "e", "ō": "o",
           "â": "a", "î": "i", "û": "u", "ê": "e", "ô": "o"}
# Marks that make the kanji-reading run: iteration marks and ヶ are read with the kanji beside them.
KANJI_LIKE = "々〆ヶヵ〇"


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
class Reading:
    """Katakana (plus pass-through characters) and, per character, the (start, end) it came from."""
    kana: str = ""
    spans: List[Tuple[int, int]] = field(default_factory=list)

    def add(self, kana, start, end):
        self.kana += kana
        self.spans.extend([(start, end)] * len(kana))


def is_kanji(ch):
    o = ord(ch)
    return (0x4E00 <= o <= 0x9FFF or 0x3400 <= o <= 0x4DBF or 0xF900 <= o <= 0xFAFF
            or 0x20000 <= o <= 0x3134F or ch in KANJI_LIKE)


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
    return read_text(text).kana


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
    """MeCab's kana reading, but its pronunciation where that differs by more than long marks:
    映像 エイゾウ/エイゾー stays エイゾウ (vowels e i o u, as the kana are written), while the
    particles は/へ/を are pronounced ワ/エ/オ."""
    if not pronunciation or len(pronunciation) != len(reading):
        return reading or pronunciation
    return "".join(r if p == "ー" and r in "アイウエオ" else p for r, p in zip(reading, pronunciation))


def mecab_readings(sentences, mecab=None):
    """Run MeCab once over several kanji-bearing strings; per string a list of (surface, katakana
    or '' when the dictionary does not know the word)."""
    command = [mecab or MECAB, "-F", "%m\\t%f[7]\\t%f[8]\\n", "-U", "%m\\t\\t\\n", "-E", "EOS\\n", "-B", ""]
    try:
        result = subprocess.run(command, input="\n".join(sentences) + "\n", capture_output=True,
                                text=True, encoding="utf-8", timeout=60)
    except (FileNotFoundError, PermissionError):
        raise HyojoError("reading kanji needs the `%s` program, which was not found: %s"
                         % (command[0], INSTALL_MECAB)) from None
    except subprocess.TimeoutExpired:
        raise HyojoError("MeCab did not answer within 60 s while reading %r" % sentences[0][:40]) from None
    lines = result.stdout.splitlines()
    # MeCab exits 0 even without a dictionary, so trust only complete output.
    if result.returncode != 0 or lines.count("EOS") != len(sentences):
        detail = (result.stderr.strip().splitlines() or ["no output"])[0]
        raise HyojoError("MeCab could not read the text (%s): %s" % (detail, INSTALL_MECAB))
    words, out = [], []
    for line in lines:
        if line == "EOS":
            out.append(words)
            words = []
            continue
        surface, _, rest = line.partition("\t")
        reading, _, pronunciation = rest.partition("\t")
        # entries without a reading print * (or nothing) in those fields
        reading, pronunciation = (to_katakana(f) if f != "*" else "" for f in (reading, pronunciation))
        if reading and not all(is_kana(c) for c in reading):
            raise HyojoError("MeCab gave %r as the reading of %r, not kana; its dictionary is not IPAdic-like: %s"
                             % (reading, surface, INSTALL_MECAB))
        out_kana = _merge_reading(reading, pronunciation)
        words.append((surface, out_kana))
    return out


def _read_kanji_runs(runs, out_pieces, text, mecab):
    """Readings of every (start, run) holding kanji, in one MeCab call; fills out_pieces[start]."""
    if not runs:
        return
    results = mecab_readings([norm for _, norm, _ in runs], mecab)
    for (start, norm, spans), words in zip(runs, results):
        piece = Reading()
        pos = 0
        for surface, kana in words:
            at = norm.find(surface, pos)
            if at < 0:
                raise HyojoError("MeCab returned the word %r, which is not in %r" % (surface, norm))
            a, b = spans[at][0], spans[at + len(surface) - 1][1]
            if not kana:
                if all(is_kana(c) for c in surface):
                    kana = to_katakana(surface)
                else:
                    raise HyojoError("MeCab has no reading for %r at position %d of %r; write that word in kana"
                                     % (text[a:b], a, text))
            if len(kana) == len(surface) and all(is_kana(c) for c in surface):
                # kana written as kana keep one span per character
                for k, (c0, c1) in zip(kana, spans[at:at + len(surface)]):
                    piece.add(k, c0, c1)
            else:
                piece.add(kana, a, b)
            pos = at + len(surface)
        out_pieces[start] = piece


def read_text(text, mecab=None):
    """Any mix of kana, romaji and kanji (plus punctuation) -> Reading in katakana.

    Kanji, with the kana around them (okurigana and particles give MeCab its context), go through
    MeCab; text without kanji never starts it. ``mecab`` overrides the executable for tests or
    unusual installs. Characters that are neither are passed through for ``morae.segment``.
    """
    norm, spans = _normalize(text)
    pieces = {}  # start index in norm -> Reading of a run read as a whole
    kanji_runs, i, n = [], 0, len(norm)
    while i < n:
        c = norm[i]
        if is_kana(c) or is_kanji(c):
            j = i
            while j < n and (is_kana(norm[j]) or is_kanji(norm[j])):
                j += 1
            if any(is_kanji(ch) for ch in norm[i:j]):
                kanji_runs.append((i, norm[i:j], spans[i:j]))
            i = j
        elif is_romaji_letter(c):
            j = i
            while j < n and (is_romaji_letter(norm[j]) or norm[j] in "'-"):
                j += 1
            piece = Reading()
            _read_romaji(norm[i:j], spans[i:j], piece, text)
            pieces[i] = (piece, j)
            i = j
        else:
            i += 1
    kanji = {}
    _read_kanji_runs(kanji_runs, kanji, text, mecab)
    for start, norm_run, _ in kanji_runs:
        pieces[start] = (kanji[start], start + len(norm_run))

    out = Reading()
    i = 0
    while i < n:
        if i in pieces:
            piece, i = pieces[i]
            out.kana += piece.kana
            out.spans.extend(piece.spans)
        else:
            out.add(to_katakana(norm[i]), *spans[i])
            i += 1
    return out
