"""hyojo.core.speech.kana: romaji (Hepburn, kunrei), hiragana and MeCab readings to katakana with spans."""
import shutil

import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech.kana import read_text, romaji_to_katakana, to_katakana

needs_mecab = pytest.mark.skipif(shutil.which("mecab") is None, reason="needs the mecab program")


@pytest.mark.parametrize("romaji, kana", [
    ("daigaku", "ダイガク"), ("DaiGaku", "ダイガク"),
    ("sya", "シャ"), ("sha", "シャ"), ("tu", "ツ"), ("tsu", "ツ"), ("si", "シ"), ("shi", "シ"),
    ("ti", "チ"), ("chi", "チ"), ("zi", "ジ"), ("ji", "ジ"), ("fu", "フ"), ("hu", "フ"),
    ("tya", "チャ"), ("cha", "チャ"), ("zyo", "ジョ"), ("jo", "ジョ"), ("kyouto", "キョウト"),
    ("kitte", "キッテ"), ("matcha", "マッチャ"), ("kocchi", "コッチ"), ("zasshi", "ザッシ"),
    ("hon'ya", "ホンヤ"), ("honya", "ホニャ"), ("shin-ya", "シンヤ"), ("kon'nichiwa", "コンニチワ"),
    ("onna", "オンナ"), ("konnnichiha", "コンニチハ"), ("hon", "ホン"), ("shimbun", "シンブン"),
    ("sampo", "サンポ"), ("Tōkyō", "トーキョー"), ("Tôkyô", "トーキョー"), ("ā", "アー"), ("ra-men", "ラーメン"),
    ("housei", "ホウセイ"), ("Ohno", "オーノ"), ("fairu", "ファイル"), ("vaiorin", "ヴァイオリン"),
    ("wo", "ヲ"), ("ｄａｉｇａｋｕ", "ダイガク"),
])
def test_romaji(romaji, kana):
    assert romaji_to_katakana(romaji) == kana


def test_romaji_keeps_punctuation_and_spans():
    r = read_text("kitte, hon'ya.")
    assert r.kana == "キッテ, ホンヤ."
    assert r.spans[:3] == [(0, 2), (2, 3), (3, 5)]
    assert r.spans[r.kana.index("ン")] == (9, 11)  # n' is one ん


def test_bad_romaji_names_position():
    with pytest.raises(HyojoError, match=r"'qa'.*position 2 of 'a qa'"):
        romaji_to_katakana("a qa")


def test_hiragana_to_katakana():
    assert to_katakana("きゃりーぱみゅぱみゅ") == "キャリーパミュパミュ"
    assert to_katakana("abc、") == "abc、"


def test_half_width_and_combining_marks():
    r = read_text("ｶﾞｯｺｳ")
    assert r.kana == "ガッコウ" and r.spans[0] == (0, 2)
    assert read_text("か\u3099").kana == "ガ"


def test_kana_never_needs_mecab():
    r = read_text("アメリカ、ひらがな daigaku", mecab="/nonexistent/mecab")
    assert r.kana == "アメリカ、ヒラガナ ダイガク"


def test_missing_mecab_says_what_to_install():
    with pytest.raises(HyojoError, match="mecab-ipadic-utf8"):
        read_text("大学", mecab="/nonexistent/mecab")


def test_mecab_without_dictionary_says_what_to_install(tmp_path):
    fake = tmp_path / "mecab"
    fake.write_text("#!/bin/sh\necho 'param.cpp(69) [ifs] no such file or directory: /usr/local/etc/mecabrc' >&2\n")
    fake.chmod(0o755)
    with pytest.raises(HyojoError, match=r"mecabrc.*mecab-ipadic-utf8"):
        read_text("大学", mecab=str(fake))


def test_word_without_reading_is_named(tmp_path):
    fake = tmp_path / "mecab"
    fake.write_text("#!/bin/sh\ncat >/dev/null\nprintf '\\345\\244\\247\\345\\255\\246\\t*\\t*\\nEOS\\n'\n")
    fake.chmod(0o755)
    with pytest.raises(HyojoError, match=r"no reading for '大学' at position 2 of 'ア、大学'"):
        read_text("ア、大学", mecab=str(fake))


@needs_mecab
@pytest.mark.parametrize("text, kana", [
    ("大学", "ダイガク"), ("法政", "ホウセイ"), ("映像", "エイゾウ"),
    # particles are read as said: は -> ワ, へ -> エ; okurigana give MeCab its context
    ("東京へ行った", "トウキョウエイッタ"), ("今日は", "キョウワ"),
])
def test_mecab_readings(text, kana):
    assert read_text(text).kana == kana


@needs_mecab
def test_mecab_spans_point_at_words():
    r = read_text("大学へ、キネクト社")
    assert r.kana == "ダイガクエ、キネクトシャ"
    assert r.spans[:4] == [(0, 2)] * 4          # a kanji word: all its kana share its span
    assert r.spans[4] == (2, 3)                 # へ read as エ keeps its own character
    assert r.spans[6:10] == [(4, 5), (5, 6), (6, 7), (7, 8)]  # a word MeCab does not know, kept as kana
    assert r.spans[10:] == [(8, 9), (8, 9)]


@needs_mecab
def test_unreadable_word_is_named():
    with pytest.raises(HyojoError, match="write that word in kana"):
        read_text("\U00020bb7ヱ")  # 𠮷: a kanji IPAdic has no reading for
