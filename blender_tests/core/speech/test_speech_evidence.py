"""The speech numbers of the evaluation report: the reading measured on the JSUT sentences, and
the alignment results read from a file, or said to be missing, never invented."""
import json
import os

import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech import dictionary
from hyojo.core.speech.speech_evidence import alignment_numbers, reading_numbers

CORPUS = os.path.join(os.path.dirname(__file__), "..", "..", "data", "jsut_basic5000", "basic5000_kana.tsv")


def test_reading_numbers_on_the_corpus_or_the_reason():
    numbers = reading_numbers(CORPUS, limit=20)
    if dictionary.choose() is None:
        assert not numbers["available"] and "MeCab" in numbers["reason"]
        return
    assert numbers["available"] and numbers["sentences"] == 20 and numbers["corpus"] == "jsut_basic5000"
    assert 0.0 <= numbers["mora_error_rate"] < 0.1 and numbers["closure_recall"] > 0.8
    missing = reading_numbers(os.path.join(os.path.dirname(CORPUS), "nothing.tsv"))
    assert not missing["available"] and "nothing.tsv" in missing["reason"]


def test_alignment_numbers_are_read_or_reported_missing(tmp_path):
    assert not alignment_numbers(None)["available"] and "--alignment" in alignment_numbers(None)["reason"]
    good = tmp_path / "alignment.json"
    good.write_text(json.dumps({"median_ms": 11.5, "p95_ms": 38.0}))
    numbers = alignment_numbers(str(good))
    assert numbers["available"] and numbers["median_ms"] == 11.5 and numbers["source"] == str(good)
    for text in ("not json", "[1, 2]"):
        bad = tmp_path / "bad.json"
        bad.write_text(text)
        with pytest.raises(HyojoError, match="bad.json"):
            alignment_numbers(str(bad))
    with pytest.raises(HyojoError, match="absent.json"):
        alignment_numbers(str(tmp_path / "absent.json"))
