"""A table of segmentation cases: every kana syllable (plain, voiced, youon) in hiragana, katakana,
Hepburn and kunrei romaji, plus words with sokuon, hatsuon, long vowels and punctuation. Each row
gives the vowels and the lip closures expected, written from the kana chart, not from the code."""
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech.morae import text_to_morae

# hiragana, Hepburn, kunrei (same when empty), vowel
SYLLABLES = """
あ a - a|い i - i|う u - u|え e - e|お o - o|か ka - a|き ki - i|く ku - u|け ke - e|こ ko - o
さ sa - a|し shi si i|す su - u|せ se - e|そ so - o|た ta - a|ち chi ti i|つ tsu tu u|て te - e|と to - o
な na - a|に ni - i|ぬ nu - u|ね ne - e|の no - o|は ha - a|ひ hi - i|ふ fu hu u|へ he - e|ほ ho - o
ま ma - a|み mi - i|む mu - u|め me - e|も mo - o|や ya - a|ゆ yu - u|よ yo - o
ら ra - a|り ri - i|る ru - u|れ re - e|ろ ro - o|わ wa - a|を wo - o
が ga - a|ぎ gi - i|ぐ gu - u|げ ge - e|ご go - o|ざ za - a|じ ji zi i|ず zu - u|ぜ ze - e|ぞ zo - o
だ da - a|で de - e|ど do - o|ば ba - a|び bi - i|ぶ bu - u|べ be - e|ぼ bo - o
ぱ pa - a|ぴ pi - i|ぷ pu - u|ぺ pe - e|ぽ po - o
きゃ kya - a|きゅ kyu - u|きょ kyo - o|しゃ sha sya a|しゅ shu syu u|しょ sho syo o
ちゃ cha tya a|ちゅ chu tyu u|ちょ cho tyo o|にゃ nya - a|にゅ nyu - u|にょ nyo - o
ひゃ hya - a|ひゅ hyu - u|ひょ hyo - o|みゃ mya - a|みゅ myu - u|みょ myo - o
りゃ rya - a|りゅ ryu - u|りょ ryo - o|ぎゃ gya - a|ぎゅ gyu - u|ぎょ gyo - o
じゃ ja zya a|じゅ ju zyu u|じょ jo zyo o|びゃ bya - a|びゅ byu - u|びょ byo - o
ぴゃ pya - a|ぴゅ pyu - u|ぴょ pyo - o
"""
ROWS = [tuple(cell.split()) for cell in SYLLABLES.replace("\n", "|").split("|") if cell.strip()]


def katakana(hiragana):
    return "".join(chr(ord(c) + 0x60) if "ぁ" <= c <= "ゖ" else c for c in hiragana)


def vowels_of(text):
    return "".join(m.vowel or "-" for m in text_to_morae(text) if m.kind != "pause")


@pytest.mark.parametrize("kana, hepburn, kunrei, vowel", ROWS, ids=[r[1] for r in ROWS])
def test_syllable_in_every_script(kana, hepburn, kunrei, vowel):
    spellings = [kana, katakana(kana), hepburn] + ([kunrei] if kunrei != "-" else [])
    for text in spellings:
        morae = text_to_morae(text)
        assert len(morae) == 1 and morae[0].vowel == vowel, (text, morae)
        assert morae[0].bilabial_closure == (hepburn[0] in "mbp"), (text, morae)
    assert len({text_to_morae(t)[0].text for t in spellings}) == 1, spellings


WORDS = [  # text, vowels ("-" for ン and ッ), closures
    ("がっこう", "a-ou", 0), ("きって", "i-e", 0), ("いっぱい", "i-ai", 2), ("ざっぴ", "a-i", 2),
    ("しんぶん", "i-u-", 2), ("こんにちは", "o-iia", 0), ("さんま", "a-a", 2), ("てんぷら", "e-ua", 2),
    ("おかあさん", "oaaa-", 0), ("コーヒー", "ooii", 0), ("ラーメン", "aae-", 1), ("とうきょう", "ouou", 0),
    ("ファイル", "aiu", 0), ("ティーシャツ", "iiau", 0), ("ヴァイオリン", "aioi-", 1), ("ウィキ", "ii", 0),
    ("gakkou", "a-ou", 0), ("shinbun", "i-u-", 2), ("sinbun", "i-u-", 2), ("tyotto", "o-o", 0),
    ("kin'en", "i-e-", 0), ("kinen", "ie-", 0), ("ramen", "ae-", 1), ("マグロ、ブリ。", "auoui", 2),
]


@pytest.mark.parametrize("text, vowels, closures", WORDS, ids=[w[0] for w in WORDS])
def test_words(text, vowels, closures):
    morae = [m for m in text_to_morae(text) if m.kind != "pause"]
    got = "".join(m.vowel if m.kind in ("cv", "vowel", "long") else "-" for m in morae)
    assert got == vowels, (text, [(m.text, m.kind, m.vowel) for m in morae])
    assert sum(m.bilabial_closure for m in morae) == closures, (text, [(m.text, m.bilabial_closure) for m in morae])


@pytest.mark.parametrize("text, where", [("か☃き", "☃"), ("abc1", "1"), ("qx", "q")])
def test_bad_characters_are_named(text, where):
    with pytest.raises(HyojoError, match=where):
        text_to_morae(text)
