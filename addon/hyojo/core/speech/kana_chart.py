"""The katakana chart: each kana's onset and vowel, shared by the mora splitter and the number reader;
and which characters are kanji, shared by the kana reader and its word corrections."""

# Marks that make the kanji-reading run: iteration marks and ヶ are read with the kanji beside them.
KANJI_LIKE = "々〆ヶヵ〇"

SMALL_Y = {"ャ": "a", "ュ": "u", "ョ": "o"}
SMALL_VOWEL = {"ァ": "a", "ィ": "i", "ゥ": "u", "ェ": "e", "ォ": "o"}


def _kana_table():
    table = {}
    rows = {"": "アイウエオ", "k": "カキクケコ", "g": "ガギグゲゴ", "s": "サシスセソ", "z": "ザジズゼゾ",
            "t": "タチツテト", "d": "ダヂヅデド", "n": "ナニヌネノ", "h": "ハヒフヘホ", "b": "バビブベボ",
            "p": "パピプペポ", "m": "マミムメモ", "y": "ヤ-ユ-ヨ", "r": "ラリルレロ", "w": "ワヰ-ヱヲ"}
    for c, kana in rows.items():
        for v, k in zip("aiueo", kana):
            if k != "-":
                table[k] = (c, v)
    table.update({"シ": ("sh", "i"), "チ": ("ch", "i"), "ツ": ("ts", "u"), "ジ": ("j", "i"), "ヂ": ("j", "i"),
                  "ヅ": ("z", "u"), "フ": ("f", "u"), "ヴ": ("v", "u"),
                  # ヰ ヱ ヲ are said i e o today (VOICEVOX reads を as o)
                  "ヰ": ("", "i"), "ヱ": ("", "e"), "ヲ": ("", "o"),
                  "ヵ": ("k", "a"), "ヶ": ("k", "e"), "ヮ": ("w", "a")})
    return table


KANA = _kana_table()


def is_kanji(ch):
    o = ord(ch)
    return (0x4E00 <= o <= 0x9FFF or 0x3400 <= o <= 0x4DBF or 0xF900 <= o <= 0xFAFF
            or 0x20000 <= o <= 0x3134F or ch in KANJI_LIKE)
