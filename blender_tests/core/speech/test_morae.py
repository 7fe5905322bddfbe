"""hyojo.core.speech.morae: morae from kana, romaji and kanji, with vowels, kinds, lip flags and spans,
and a table of every syllable in every script."""
import shutil

import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech.kana import to_katakana
from hyojo.core.speech.morae import kana_for, segment, text_to_morae, vowels

needs_mecab = pytest.mark.skipif(shutil.which("mecab") is None, reason="needs the mecab program")

# The paper's ten words: reading, vowels, and which morae close the lips.
PAPER_WORDS = [
    ("大学", "ダイガク", "a i a u", []),
    ("アメリカ", "アメリカ", "a e i a", ["メ"]),
    ("イタリア", "イタリア", "i a i a", []),
    ("キネクト", "キネクト", "i e u o", []),
    ("ウミガメ", "ウミガメ", "u i a e", ["ミ", "メ"]),
    ("ブラジル", "ブラジル", "u a i u", ["ブ"]),
    ("映像", "エイゾウ", "e i o u", []),
    ("エジプト", "エジプト", "e i u o", ["プ"]),
    ("ソビエト", "ソビエト", "o i e o", ["ビ"]),
    ("法政", "ホウセイ", "o u e i", []),
]


def summary(text, **kw):
    return [(m.text, m.consonant, m.vowel, m.kind) for m in text_to_morae(text, **kw)]


@needs_mecab
@pytest.mark.parametrize("word, reading, vowel_list, closed", PAPER_WORDS)
def test_paper_words(word, reading, vowel_list, closed):
    # the paper spells its words as kana write them: --spelling
    morae = text_to_morae(word, spelling=True)
    assert "".join(m.text for m in morae) == reading
    assert " ".join(vowels(morae)) == vowel_list
    assert [m.text for m in morae if m.bilabial_closure] == closed
    assert all(m.source_span[1] <= len(word) for m in morae)


SAID = {"映像": ("エーゾー", "e e o o"), "法政": ("ホーセー", "o o e e")}


@needs_mecab
@pytest.mark.parametrize("word, reading, vowel_list, closed", PAPER_WORDS)
def test_paper_words_as_said(word, reading, vowel_list, closed):
    # by default the long vowels of 映像 and 法政 are held as one vowel, as speakers say them
    reading, vowel_list = SAID.get(word, (reading, vowel_list))
    morae = text_to_morae(word)
    assert "".join(m.text for m in morae) == reading
    assert " ".join(vowels(morae)) == vowel_list
    assert [m.text for m in morae if m.bilabial_closure] == closed


@pytest.mark.parametrize("word, reading, vowel_list, closed", [w for w in PAPER_WORDS if w[0] == w[1]])
def test_paper_katakana_words_without_mecab(word, reading, vowel_list, closed):
    morae = text_to_morae(word, mecab="/nonexistent/mecab")
    assert " ".join(vowels(morae)) == vowel_list
    assert [m.text for m in morae if m.bilabial_closure] == closed


@pytest.mark.parametrize("romaji, vowel_list", [
    ("daigaku", "a i a u"), ("amerika", "a e i a"), ("itaria", "i a i a"), ("kinekuto", "i e u o"),
    ("umigame", "u i a e"), ("burajiru", "u a i u"), ("eizou", "e i o u"), ("ejiputo", "e i u o"),
    ("sobieto", "o i e o"), ("housei", "o u e i"),
])
def test_paper_words_in_romaji(romaji, vowel_list):
    assert " ".join(vowels(text_to_morae(romaji))) == vowel_list


def test_kunrei_equals_hepburn():
    assert summary("sya si tu ti zi hu") == summary("sha shi tsu chi ji fu")


def test_source_spans_follow_the_romaji():
    morae = text_to_morae("hon'ya")
    assert [(m.text, m.kind, m.source_span) for m in morae] == [
        ("ホ", "cv", (0, 2)), ("ン", "hatsuon", (2, 4)), ("ヤ", "cv", (4, 6))]
    assert [m.text for m in text_to_morae("honya")] == ["ホ", "ニャ"]


def test_youon():
    assert summary("きゃしゅちょ") == [("キャ", "ky", "a", "cv"), ("シュ", "sh", "u", "cv"), ("チョ", "ch", "o", "cv")]
    assert [m.consonant for m in text_to_morae("ニャヒュミョリャギュビョピャジャ")] == [
        "ny", "hy", "my", "ry", "gy", "by", "py", "j"]


def test_small_vowels():
    assert summary("ファティウィヴァ") == [("ファ", "f", "a", "cv"), ("ティ", "t", "i", "cv"),
                                           ("ウィ", "w", "i", "cv"), ("ヴァ", "v", "a", "cv")]
    assert [(m.text, m.consonant) for m in text_to_morae("ディトゥシェチェツァイェクァデュフュ")] == [
        ("ディ", "d"), ("トゥ", "t"), ("シェ", "sh"), ("チェ", "ch"), ("ツァ", "ts"), ("イェ", "y"),
        ("クァ", "kw"), ("デュ", "dy"), ("フュ", "fy")]
    # the same small vowel after its own vowel draws it out
    assert summary("カァ") == [("カ", "k", "a", "cv"), ("ァ", "", "a", "long")]


def test_rounded_onsets():
    morae = text_to_morae("ワフウォカ")
    assert [m.rounded for m in morae] == [True, True, True, False]
    assert [m.rounded_vowel for m in morae] == [False, True, True, False]


def test_sokuon():
    morae = text_to_morae("kitte")
    assert [(m.text, m.kind, m.vowel) for m in morae] == [("キ", "cv", "i"), ("ッ", "sokuon", None), ("テ", "cv", "e")]
    assert not morae[1].bilabial_closure
    assert [m.bilabial_closure for m in text_to_morae("いっぱい")] == [False, True, True, False]


def test_hatsuon_closes_only_before_bilabials():
    def closure_of_n(text):
        return [m.bilabial_closure for m in text_to_morae(text) if m.kind == "hatsuon"]
    assert closure_of_n("さんま") == [True]
    assert closure_of_n("しんぶん") == [True, False]   # ん before ぶ closes; final ん does not
    assert closure_of_n("かんぱい") == [True]
    assert closure_of_n("かんじ") == [False]
    assert closure_of_n("ほんや") == [False]
    assert closure_of_n("shimbun") == [True, False]


def test_long_vowel_mark_repeats_the_vowel():
    morae = text_to_morae("ラーメン")
    assert [(m.kind, m.vowel) for m in morae] == [("cv", "a"), ("long", "a"), ("cv", "e"), ("hatsuon", None)]
    assert vowels(morae) == ["a", "a", "e"]


def test_pauses():
    morae = text_to_morae("アメ、アメ。アメ アメ!? アメ", keep_edge_pauses=True)
    pauses = [(m.text, m.source_span) for m in morae if m.is_pause]
    assert pauses == [("、", (2, 3)), ("。", (5, 6)), (" ", (8, 9)), ("。", (11, 14))]  # "!? " is one long pause
    edged = text_to_morae("、アメ。", keep_edge_pauses=True)
    assert [m.kind for m in edged] == ["pause", "vowel", "cv", "pause"]
    assert [m.kind for m in text_to_morae("、アメ。")] == ["vowel", "cv"]


def test_brackets_are_silent():
    assert summary("「アメ」") == summary("アメ")


@pytest.mark.parametrize("text, message", [
    ("アメ☆リカ", r"unknown character '☆' at position 2 of 'アメ☆リカ'"),
    ("ーア", r"long vowel mark 'ー' at position 0 .*follows no vowel"),
    ("kq", r"romaji 'kq' at position 0"),
])
def test_unknown_characters(text, message):
    with pytest.raises(HyojoError, match=message):
        text_to_morae(text, mecab="/nonexistent/mecab", strict=True)


def test_unknown_characters_become_pauses_with_a_warning():
    warnings = []
    morae = text_to_morae("アメ☆リカ", mecab="/nonexistent/mecab", warnings=warnings)
    assert [m.text for m in morae] == ["ア", "メ", " ", "リ", "カ"]
    assert [(w.word, w.start) for w in warnings] == [("☆", 2)] and "skipped as a pause" in warnings[0].message


def test_katakana_dot_is_no_pause():
    # ・ inside a name: ン still closes the lips before ペ
    morae = text_to_morae("アイリーン・ペパーバーグ")
    assert [m.text for m in morae if m.bilabial_closure] == ["ン", "ペ", "パ", "バ"]


def test_segment_plain_kana():
    morae = segment("だいがく")
    assert [m.text for m in morae] == ["ダ", "イ", "ガ", "ク"] and morae[3].source_span == (3, 4)


def test_kana_for():
    assert kana_for("k", "a") == "カ" and kana_for("ky", "o") == "キョ" and kana_for("t", "i") == "ティ"
    assert kana_for("j", "i") == "ジ" and kana_for("z", "u") == "ズ" and kana_for("", "o") == "オ"
    assert kana_for("x", "a") is None


@needs_mecab
def test_mixed_sentence():
    assert "".join(m.text for m in text_to_morae("今日は、大学へ行った。", spelling=True)) == "キョウワ、ダイガクエイッタ"
    morae = text_to_morae("今日は、大学へ行った。")
    assert "".join(m.text for m in morae) == "キョーワ、ダイガクエイッタ"
    assert [m.kind for m in morae].count("pause") == 1
    # the first four morae come from 今日 (0, 2), ワ from は (2, 3)
    assert [m.source_span for m in morae[:3]] == [(0, 2), (0, 2), (2, 3)]


# ---- the segmentation table ---------------------------------------------------------------------
# Every kana syllable (plain, voiced, youon) in hiragana, katakana, Hepburn and kunrei romaji, plus
# words with sokuon, hatsuon, long vowels and punctuation. Each row gives the vowels and the lip
# closures expected, written from the kana chart, not from the code.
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
    # the kana chart as written (spelling): がっこう o u; as said it is o o (test below)
    morae = [m for m in text_to_morae(text, spelling=True) if not m.is_pause]
    got = "".join(m.vowel if m.kind in ("cv", "vowel", "long") else "-" for m in morae)
    assert got == vowels, (text, [(m.text, m.kind, m.vowel) for m in morae])
    assert sum(m.bilabial_closure for m in morae) == closures, (text, [(m.text, m.bilabial_closure) for m in morae])


@needs_mecab
@pytest.mark.parametrize("text, said", [
    ("がっこう", "ガッコー"), ("とうきょう", "トーキョー"), ("そうだ", "ソーダ"), ("おもう", "オモウ"),
    # katakana is read as written but for ウ after an o-row kana, held as said (ヒョウタン ヒョータン)
    ("ガッコウ", "ガッコー"), ("ボウル", "ボール"),
])
def test_hiragana_long_vowels_as_said(text, said):
    assert "".join(m.text for m in text_to_morae(text)) == said
    assert "".join(m.text for m in text_to_morae(text, spelling=True)) == to_katakana(text)


@pytest.mark.parametrize("text, where", [("か☃き", "☃"), ("abc", "'abc' at position 0"), ("qx", "q")])
def test_bad_characters_are_named(text, where):
    with pytest.raises(HyojoError, match=where):
        text_to_morae(text, strict=True)
