"""hyojo.core.speech.kana: romaji (Hepburn, kunrei), hiragana and MeCab readings to katakana with spans."""
import shutil

import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech.kana import Options, read_text, romaji_to_katakana, to_katakana
from hyojo.core.speech.kana_chart import is_kanji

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
    r = read_text("ｶﾞｯｺｳ", options=Options(spelling=True))
    assert r.kana == "ガッコウ" and r.spans[0] == (0, 2)
    assert read_text("ｶﾞｯｺｳ").kana == "ガッコー"  # as said, the written ウ holds the vowel
    assert read_text("か\u3099").kana == "ガ"


def test_kana_never_needs_mecab():
    r = read_text("アメリカ、ひらがな daigaku", mecab="/nonexistent/mecab")
    assert r.kana == "アメリカ、ヒラガナ ダイガク"


def test_missing_mecab_says_what_to_install():
    with pytest.raises(HyojoError, match="unidic-mecab"):
        read_text("大学", mecab="/nonexistent/mecab")


def fake_mecab(tmp_path, script):
    """An executable `mecab` that runs the given shell lines instead of MeCab."""
    fake = tmp_path / "mecab"
    fake.write_text("#!/bin/sh\n" + script + "\n")
    fake.chmod(0o755)
    return str(fake)


def test_mecab_without_dictionary_says_what_to_install(tmp_path):
    mecab = fake_mecab(tmp_path, "echo 'param.cpp(69) [ifs] no such file or directory: /usr/local/etc/mecabrc' >&2")
    with pytest.raises(HyojoError, match=r"mecabrc.*unidic-mecab"):
        read_text("大学", mecab=mecab)


def test_word_without_reading_is_named(tmp_path):
    # every dictionary this fake MeCab stands for knows no reading, so KANJIDIC reads 大学 kanji by kanji;
    # like MeCab it answers each input line at once
    mecab = fake_mecab(tmp_path, "while read line; do printf '\\345\\244\\247\\345\\255\\246\\t*\\t*\\nEOS\\n'; done")
    with pytest.raises(HyojoError, match=r"'大学' at position 2 of 'ア、大学': in no dictionary; write that word in kana"):
        read_text("ア、大学", mecab=mecab, options=Options(strict=True))
    r = read_text("ア、大学", mecab=mecab)
    assert r.kana == "ア、ダイガク" and [(w.word, w.start, w.end) for w in r.warnings] == [("大学", 2, 4)]
    assert "KANJIDIC" in r.warnings[0].message


@needs_mecab
@pytest.mark.parametrize("text, spelled, said", [
    ("大学", "ダイガク", "ダイガク"), ("法政", "ホウセイ", "ホーセー"), ("映像", "エイゾウ", "エーゾー"),
    # particles are read as said in both modes: は -> ワ, へ -> エ, を -> オ; okurigana give MeCab its context
    ("東京へ行った", "トウキョウエイッタ", "トーキョーエイッタ"), ("今日は", "キョウワ", "キョーワ"),
    ("映画を観光", "エイガオカンコウ", "エーガオカンコー"), ("クリスは来た", "クリスワキタ", "クリスワキタ"),
    ("ついタバコを吸う", "ツイタバコオスウ", "ツイタバコオスウ"),  # kana say their own voicing
    # a hyphen between words is a gap, not a long vowel; phone numbers are read digit by digit
    ("応力-ひずみ曲線", "オウリョク ヒズミキョクセン", "オーリョク ヒズミキョクセン"),
    ("において-鼓索", "ニオイテ コサク", "ニオイテ コサク"),
    ("４８６ー２４３５です", "ヨンハチロク、ニーヨンサンゴーデス", "ヨンハチロク、ニーヨンサンゴーデス"),
])
def test_mecab_readings(text, spelled, said):
    assert read_text(text, options=Options(spelling=True)).kana == spelled
    assert read_text(text).kana == said


@needs_mecab
@pytest.mark.parametrize("text, said", [
    # kana conjunctions ending in the particle は are said ワ; a は that starts a verb stays ハ
    ("あるいは、", "アルイワ、"), ("もしくは", "モシクワ"), ("または", "マタワ"), ("はねかえす", "ハネカエス"),
])
def test_kana_conjunctions_say_their_particle(text, said):
    assert read_text(text).kana == said


@needs_mecab
@pytest.mark.parametrize("text, said", [
    # MeCab sees the numbers beside a run, so its edges parse as in the sentence: へ after 5階 is a
    # particle, は before 1つ too; the numbers themselves are read by numbers.py
    ("5階へは、", "ゴカイエワ、"), ("選ぶべきはただ1つ、", "エラブベキワタダヒトツ、"), ("2時間後の便", "ニジカンゴノビン"),
])
def test_runs_are_read_with_the_numbers_beside_them(text, said):
    r = read_text(text)
    assert r.kana == said and len(r.spans) == len(r.kana)


@needs_mecab
def test_mecab_spans_point_at_words():
    r = read_text("大学へ、キネクト社")
    assert r.kana == "ダイガクエ、キネクトシャ"
    assert r.spans[:4] == [(0, 2)] * 4          # a kanji word: all its kana share its span
    assert r.spans[4] == (2, 3)                 # へ read as エ keeps its own character
    assert r.spans[6:10] == [(4, 5), (5, 6), (6, 7), (7, 8)]  # katakana keep one span per character
    assert r.spans[10:] == [(8, 9), (8, 9)]


@needs_mecab
def test_unreadable_word_is_named():
    with pytest.raises(HyojoError, match="'\U00020bb7' at position 0 of .*: cannot be read.*; write that word in kana"):
        read_text("\U00020bb7ヱ", options=Options(strict=True))  # 𠮷: a kanji no dictionary reads
    r = read_text("\U00020bb7ヱ")
    assert r.kana == " ヱ" and r.warnings[0].word == "\U00020bb7" and "skipped as a pause" in r.warnings[0].message


@needs_mecab
@pytest.mark.parametrize("text, kana, word", [
    ("仔馬を", "コウマオ", None),                      # UniDic knows it; IPAdic did not
    ("去々年", "キョキョネン", "去々"),                  # 々 repeats the kanji before it
    ("逓騎哨", None, "逓騎"),                            # KANJIDIC spells テイキ; as said テーキ
])
def test_fallbacks_never_refuse(text, kana, word):
    r = read_text(text)
    if kana is not None:
        assert r.kana == kana
    assert [w.word for w in r.warnings][:1] == ([word] if word else [w.word for w in r.warnings][:1])
    if word == "逓騎":
        assert r.kana.startswith("テーキ") and read_text(text, options=Options(spelling=True)).kana.startswith("テイキ")


@pytest.mark.parametrize("text, said", [
    # ウ after an o-row kana holds the vowel, with or without MeCab knowing the word; ウェ is one mora
    ("ヒョウタンから", "ヒョータンカラ"), ("ガチョウを見た", "ガチョーオミタ"), ("ノウハウ", "ノーハウ"),
    ("ソフトウェアの", "ソフトウェアノ"), ("ロープウェイで", "ロープウェイデ"),
    # ヴ stays as written (UniDic says バ); エイ is held only where the dictionary holds it
    ("エヴェレスト山", "エヴェレストサン"), ("クラスメイト達", "クラスメートタチ"), ("ゼイロン", "ゼイロン"),
])
def test_katakana_is_said_as_written(text, said):
    if any(is_kanji(c) for c in text) and shutil.which("mecab") is None:
        pytest.skip("needs the mecab program")
    assert read_text(text).kana == said
    # spelled as written, the kana stay as they are
    assert read_text(text, options=Options(spelling=True)).kana.startswith(text[:2])


def test_hiragana_particles_without_mecab_are_read_as_written():
    # kana alone never needs MeCab: without it は stays ハ and う stays ウ, and nothing fails
    assert read_text("わたしは、がっこう", mecab="/nonexistent/mecab").kana == "ワタシハ、ガッコウ"


@needs_mecab
def test_a_batch_reads_like_single_texts():
    from hyojo.core.speech.kana import read_texts
    texts = ["映像", "キツネは、穴へ", "1877年", "去々年", "アメ"]
    batch = read_texts(texts)
    for text, reading in zip(texts, batch):
        single = read_text(text)
        assert (reading.kana, reading.spans, reading.warnings) == (single.kana, single.spans, single.warnings)
    assert batch[1].kana == "キツネワ、アナエ"


def test_unknown_dictionary_is_named():
    with pytest.raises(HyojoError, match="unknown dictionary 'juman'; choose one of unidic"):
        read_text("大学", options=Options(dictionary="juman"))
