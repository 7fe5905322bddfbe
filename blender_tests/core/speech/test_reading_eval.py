"""hyojo.core.speech.reading_eval: reading as said, scored on 100 JSUT basic5000 sentences with their
official kana (the whole 4000 run in `make bench-reading`)."""
import os
import shutil

import pytest

from hyojo.core.speech.dictionary import BY_NAME
from hyojo.core.speech.kana import Options
from hyojo.core.speech.morae import segment
from hyojo.core.speech.reading_eval import error_places, read_corpus, score, score_readings, tokens

CORPUS = os.path.join(os.path.dirname(__file__), "..", "..", "data", "jsut_basic5000", "basic5000_kana.tsv")
needs_unidic = pytest.mark.skipif(shutil.which("mecab") is None or not BY_NAME["unidic"].installed(),
                                  reason="needs mecab and unidic-mecab")


def test_notation_is_normalised():
    assert [t for t, _ in tokens(segment("カアヲヅヂ"))] == [t for t, _ in tokens(segment("カーオズジ"))]
    assert [t for t, _ in tokens(segment("エイ"))] != [t for t, _ in tokens(segment("エー"))]
    assert [c for _, c in tokens(segment("サンポ、ア"))] == [False, True, True, False]


@pytest.mark.parametrize("ours, reference, kind", [
    ("エイガ", "エーガ", "long vowel"), ("カンコー", "カンコウ", "long vowel"), ("チャワン", "ジャワン", "voicing"), ("カワ", "ガワ", "voicing"),
    ("ヒ", "ビ", "voicing"),
    ("キツネハ", "キツネワ", "particle"), ("シテイル", "シテル", "dropped i"), ("アトニ", "ノチニ", "other reading"),
])
def test_error_places_are_sorted_by_kind(ours, reference, kind):
    assert error_places([t for t, _ in tokens(segment(ours))], [t for t, _ in tokens(segment(reference))]) == {kind: 1}


def test_corpus_reads_with_prosody_marks_removed():
    sentences = read_corpus(CORPUS, limit=2)
    assert sentences[0].key == "BASIC5000_0001" and sentences[0].kana == "ミズヲマレーシアカラカワナクテワナラナイノデス"
    # the pause mark _ stays a pause: 木曜日、停戦会談は、...
    assert sentences[1].kana.startswith("モクヨービ、テーセンカイダンワ、")


def test_a_hatsuon_before_a_pause_is_no_closure():
    # 一難、またまた: the ン is said before the pause, so it does not close the lips for the マ after it
    assert [c for _, c in tokens(segment("イチナン、マタ"))][3] is False
    assert [c for _, c in tokens(segment("イチナンマタ"))][3] is True


@needs_unidic
def test_first_hundred_sentences():
    # floors a little under the measured figures (docs/speech.md), so a regression fails
    result = score(read_corpus(CORPUS, limit=100), Options()).to_dict()
    assert result["refused"] == 0
    assert result["mora_error_rate"] <= 0.0115, result
    assert result["sentence_accuracy"] >= 0.86, result
    assert result["closure_recall"] >= 0.98 and result["closure_precision"] >= 0.97, result


def _open_jtalk_reading():
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "bench"))
    try:
        import openjtalk_reading
    finally:
        sys.path.pop(0)
    return openjtalk_reading


def test_open_jtalk_reads_with_the_silent_voice():
    # make bench-reading compares Hyojo's reading with Open JTalk's; Debian ships Open JTalk without
    # a voice, and the bench writes the smallest one it loads
    reader = _open_jtalk_reading()
    if not reader.available():
        pytest.skip("needs open-jtalk and open-jtalk-mecab-naist-jdic")
    films, one_stick = reader.read(["映画を観光地で見た。", "一本"])
    assert films.startswith("エーガヲカンコーチデミタ") and one_stick == "イッポン"
    sentences = read_corpus(CORPUS, limit=5)
    result = score_readings(sentences, [(segment(k, strict=False), []) for k in reader.read([s.text for s in sentences])])
    assert result.sentences == 5 and result.morae > 100 and result.errors < result.morae
