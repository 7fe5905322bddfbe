"""hyojo.core.speech.morae: morae from kana, romaji and kanji, with vowels, kinds, lip flags and spans."""
import shutil

import pytest

from hyojo.core.errors import HyojoError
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
    morae = text_to_morae(word)
    assert "".join(m.text for m in morae) == reading
    assert " ".join(vowels(morae)) == vowel_list
    assert [m.text for m in morae if m.bilabial_closure] == closed
    assert all(m.source_span[1] <= len(word) for m in morae)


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
    pauses = [(m.text, m.source_span) for m in morae if m.kind == "pause"]
    assert pauses == [("、", (2, 3)), ("。", (5, 6)), (" ", (8, 9)), ("。", (11, 14))]  # "!? " is one long pause
    edged = text_to_morae("、アメ。", keep_edge_pauses=True)
    assert [m.kind for m in edged] == ["pause", "vowel", "cv", "pause"]
    assert [m.kind for m in text_to_morae("、アメ。")] == ["vowel", "cv"]


def test_brackets_are_silent():
    assert summary("「アメ」") == summary("アメ")


@pytest.mark.parametrize("text, message", [
    ("アメ☆リカ", r"unknown character '☆' at position 2 of 'アメ☆リカ'"),
    ("あ1", r"unknown digit '1' at position 1 .*kana"),
    ("ーア", r"long vowel mark 'ー' at position 0 .*follows no vowel"),
    ("kq", r"romaji 'kq' at position 0"),
])
def test_unknown_characters(text, message):
    with pytest.raises(HyojoError, match=message):
        text_to_morae(text, mecab="/nonexistent/mecab")


def test_segment_plain_kana():
    morae = segment("だいがく")
    assert [m.text for m in morae] == ["ダ", "イ", "ガ", "ク"] and morae[3].source_span == (3, 4)


def test_kana_for():
    assert kana_for("k", "a") == "カ" and kana_for("ky", "o") == "キョ" and kana_for("t", "i") == "ティ"
    assert kana_for("j", "i") == "ジ" and kana_for("z", "u") == "ズ" and kana_for("", "o") == "オ"
    assert kana_for("x", "a") is None


@needs_mecab
def test_mixed_sentence():
    morae = text_to_morae("今日は、大学へ行った。")
    assert "".join(m.text for m in morae) == "キョウワ、ダイガクエイッタ"
    assert [m.kind for m in morae].count("pause") == 1
    # the first four morae come from 今日 (0, 2), ワ from は (2, 3)
    assert [m.source_span for m in morae[:3]] == [(0, 2), (0, 2), (2, 3)]
