"""bin/hyojo morae (hyojo.cli_morae): text to timed morae as JSON, planned or imported from VOICEVOX
or .lab files, with spans into the text."""
import argparse
import json

import pytest

from hyojo import cli_morae
from hyojo.core.errors import HyojoError

from core.speech.timing_samples import LAB_SECONDS, QUERY


def parse(*argv):
    p = argparse.ArgumentParser()
    cli_morae.add_parser(p.add_subparsers(dest="command"))
    return p.parse_args(["morae", *argv])


def test_cli_plan(capsys):
    args = parse("umigame、ブラジル", "--rate", "8", "--fps", "30")
    args.run(args)
    out = json.loads(capsys.readouterr().out)
    assert out["source"] == "plan" and out["rate"] == 8 and out["fps"] == 30
    assert out["vowels"] == "u i a e u a i u"
    first = out["morae"][1]
    assert first["text"] == "ミ" and first["bilabial_closure"] is True and first["source_span"] == [1, 3]
    assert out["morae"][-1]["end_frame"] == out["duration_frames"] == round(9.5 / 8 * 30)


def test_cli_imports(tmp_path, capsys):
    q = tmp_path / "q.json"
    q.write_text(json.dumps(QUERY, ensure_ascii=False), encoding="utf-8")
    args = parse("アメ、キッテ？", "--voicevox", str(q))
    args.run(args)
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["source"] == "voicevox" and out["rate"] is None
    assert captured.err == ""  # the text pairs with the query mora for mora
    assert [m["source_span"] for m in out["morae"]] == [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 6], [5, 6]]
    assert out["morae"][-1]["added"] is True
    args = parse("アメ", "--voicevox", str(q))
    args.run(args)
    captured = capsys.readouterr()
    assert "TEXT reads as 2 morae but" in captured.err and "has 5" in captured.err
    assert json.loads(captured.out)["text_vowels"] == "a e"
    lab = tmp_path / "l.lab"
    lab.write_text(LAB_SECONDS, encoding="utf-8")
    args = parse("--lab", str(lab))
    args.run(args)
    assert json.loads(capsys.readouterr().out)["vowels"] == "a e o o a"


@pytest.mark.parametrize("argv, message", [((), "give TEXT"), (("ア", "--lab", "x.lab", "--rate", "5"), "--rate")])
def test_cli_errors(argv, message):
    args = parse(*argv)
    with pytest.raises(HyojoError, match=message):
        args.run(args)


needs_mecab = pytest.mark.skipif(__import__("shutil").which("mecab") is None, reason="needs the mecab program")


@needs_mecab
def test_cli_said_and_spelled(capsys):
    for argv, expected in ((("映像",), "e e o o"), (("映像", "--spelling"), "e i o u"),
                           (("法政", "--spelling", "--dictionary", "ipadic"), "o u e i")):
        args = parse(*argv)
        args.run(args)
        assert json.loads(capsys.readouterr().out)["vowels"] == expected, argv


@needs_mecab
def test_cli_warns_and_strict_fails(capsys):
    args = parse("去々年")
    args.run(args)
    captured = capsys.readouterr()
    assert json.loads(captured.out)["warnings"][0]["word"] == "去々" and "'去々' at position 0" in captured.err
    args = parse("去々年", "--strict")
    with pytest.raises(HyojoError, match="'去々' at position 0 of '去々年'"):
        args.run(args)


@needs_mecab
def test_cli_file_is_json_lines_and_fast(tmp_path, capsys):
    import time
    from hyojo.core.speech.reading_eval import read_corpus
    from core.speech.test_reading_eval import CORPUS
    lines = [s.text for s in read_corpus(CORPUS, limit=200)] + ["", "アメ"]
    path = tmp_path / "lines.txt"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    args = parse("--file", str(path))
    t0 = time.perf_counter()
    args.run(args)
    seconds = time.perf_counter() - t0
    out = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [o["line"] for o in out] == list(range(1, len(lines) + 1)) and out[-1]["vowels"] == "a e"
    assert out[-2]["morae"] == [] and out[0]["text"] == lines[0]
    assert len(lines) / seconds >= 50, "%.0f lines/s" % (len(lines) / seconds)


@needs_mecab
def test_cli_file_strict_reports_the_failing_line(tmp_path, capsys):
    path = tmp_path / "lines.txt"
    path.write_text("アメ\n\U00020bb7\n", encoding="utf-8")
    args = parse("--file", str(path), "--strict")
    args.run(args)
    out = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert out[0]["vowels"] == "a e" and "error" in out[1] and "position 0" in out[1]["error"]
