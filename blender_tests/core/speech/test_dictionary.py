"""core/speech/dictionary.py: MeCab runs once per dictionary and answers every later reading
through its open pipe; a MeCab that dies is started again."""
import shutil

import pytest

from hyojo.core.speech import dictionary

needs_mecab = pytest.mark.skipif(shutil.which("mecab") is None or dictionary.choose() is None,
                                 reason="needs the mecab program and a dictionary")


def _pids():
    return {command: p.process.pid for command, p in dictionary._PROCESSES.items()}


@needs_mecab
def test_one_mecab_serves_every_reading():
    best = dictionary.choose()
    first = dictionary.run(["大学"], best)
    pids = _pids()
    for _ in range(50):
        words = dictionary.run(["映像", "", "法政に行った"], best)
    assert _pids() == pids
    assert [w.surface for w in first[0]] == ["大学"]
    assert len(words) == 3 and words[1] == [] and "".join(w.surface for w in words[2]) == "法政に行った"


@needs_mecab
def test_a_mecab_that_died_is_started_again():
    best = dictionary.choose()
    dictionary.run(["大学"], best)
    for process in list(dictionary._PROCESSES.values()):
        process.process.kill()
        process.process.wait()
    assert [w.surface for w in dictionary.run(["大学"], best)[0]] == ["大学"]
