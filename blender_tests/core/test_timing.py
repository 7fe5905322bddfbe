"""hyojo.core.speech.timing: planned mora timing, VOICEVOX audio_query and .lab imports, and the CLI."""
import argparse
import copy
import json

import pytest

from hyojo import cli_morae
from hyojo.core.errors import HyojoError
from hyojo.core.speech.morae import text_to_morae, vowels
from hyojo.core.speech.timing import (CONSONANT_SHARE, MORAE_PER_SECOND_DEFAULT, PAUSE_MORAE, VOICEVOX_FRAME_RATE,
                               attach_spans, plan_timing, read_lab, read_voicevox_query, timing_from_lab,
                               timing_from_voicevox, to_frame)


def mora(text, consonant, vowel, vowel_length, consonant_length=None, pitch=5.5):
    return {"text": text, "consonant": consonant, "consonant_length": consonant_length,
            "vowel": vowel, "vowel_length": vowel_length, "pitch": pitch}


# アメ、キッテ？ as VOICEVOX would answer /audio_query (lengths picked to be easy to add up)
QUERY = {
    "accent_phrases": [
        {"moras": [mora("ア", None, "a", 0.1), mora("メ", "m", "e", 0.1, 0.05)], "accent": 1,
         "pause_mora": mora("、", None, "pau", 0.2, pitch=0.0), "is_interrogative": False},
        {"moras": [mora("キ", "k", "I", 0.04, 0.06, pitch=0.0), mora("ッ", None, "cl", 0.08, pitch=0.0),
                   mora("テ", "t", "e", 0.1, 0.04)], "accent": 1, "pause_mora": None, "is_interrogative": True},
    ],
    "speedScale": 2.0, "pitchScale": 0.0, "intonationScale": 1.0, "volumeScale": 1.0,
    "prePhonemeLength": 0.1, "postPhonemeLength": 0.2, "pauseLength": None, "pauseLengthScale": 1.0,
    "outputSamplingRate": 24000, "outputStereo": False, "kana": "ア'メ、キッテ？",
}

LAB_SECONDS = """\
0.0000000 0.1000000 silB
0.1000000 0.1500000 a
0.1500000 0.2000000 m
0.2000000 0.3000000 e
0.3000000 0.3500000 sp
0.3500000 0.4000000 ky
0.4000000 0.5000000 o:
0.5000000 0.5500000 q
0.5500000 0.6000000 p
0.6000000 0.7000000 a
0.7000000 0.7500000 N
0.7500000 0.9000000 silE
"""
LAB_EXPECTED = [("ア", "vowel", "a", 0.10, 0.10, 0.15), ("メ", "cv", "e", 0.15, 0.20, 0.30),
                ("、", "pause", None, 0.30, 0.30, 0.35), ("キョ", "cv", "o", 0.35, 0.40, 0.45),
                ("ー", "long", "o", 0.45, 0.45, 0.50), ("ッ", "sokuon", None, 0.50, 0.50, 0.55),
                ("パ", "cv", "a", 0.55, 0.60, 0.70), ("ン", "hatsuon", None, 0.70, 0.70, 0.75)]


def hts(text):
    """The same labels in HTS's 100 ns integers."""
    lines = []
    for line in text.splitlines():
        a, b, p = line.split()
        lines.append("%d %d %s" % (round(float(a) * 1e7), round(float(b) * 1e7), p))
    return "\n".join(lines) + "\n"


def rows(timeline):
    return [(t.mora.text, t.mora.kind, t.mora.vowel, round(t.start, 6), round(t.vowel_start, 6), round(t.end, 6))
            for t in timeline.morae]


# ---- planned timing ---------------------------------------------------------------------------

def test_default_rate_is_documented_value():
    assert MORAE_PER_SECOND_DEFAULT == 6.5
    assert PAUSE_MORAE["、"] == 1.5 and PAUSE_MORAE["。"] == 3.0


def test_plan_even_morae_and_pauses():
    morae = text_to_morae("アメ、アメ。アメ")
    plan = plan_timing(morae, rate=5, fps=24)
    lengths = [round(t.end - t.start, 6) for t in plan.morae]
    assert lengths == [0.2, 0.2, 0.3, 0.2, 0.2, 0.6, 0.2, 0.2]
    assert plan.duration == pytest.approx(2.1)
    assert [t.start_frame for t in plan.morae] == [0, 5, 10, 17, 22, 26, 41, 46]
    assert plan.morae[-1].end_frame == plan.duration_frames == 50
    me = plan.morae[1]
    assert me.vowel_start == pytest.approx(me.start + CONSONANT_SHARE * 0.2)
    assert plan.morae[0].vowel_start == plan.morae[0].start  # ア has no consonant
    for a, b in zip(plan.morae, plan.morae[1:]):
        assert a.end == pytest.approx(b.start)


def test_plan_options():
    morae = text_to_morae("ア、ア")
    plan = plan_timing(morae, rate=10, fps=30, pause_morae={"、": 1.0}, start=1.0)
    assert [round(t.start, 6) for t in plan.morae] == [1.0, 1.1, 1.2]
    assert plan.morae[0].start_frame == 30
    assert to_frame(0.5 / 24, 24) == 1


@pytest.mark.parametrize("kw, message", [({"rate": 0}, "rate"), ({"rate": float("nan")}, "rate"),
                                         ({"fps": -1}, "fps")])
def test_plan_rejects_bad_numbers(kw, message):
    with pytest.raises(HyojoError, match=message):
        plan_timing(text_to_morae("ア"), **kw)


# ---- VOICEVOX ---------------------------------------------------------------------------------

def test_voicevox_exact():
    timeline = timing_from_voicevox(copy.deepcopy(QUERY), fps=24, engine_rounding=False)
    assert rows(timeline) == [
        ("ア", "vowel", "a", 0.05, 0.05, 0.1), ("メ", "cv", "e", 0.1, 0.125, 0.175),
        ("、", "pause", None, 0.175, 0.175, 0.275), ("キ", "cv", "i", 0.275, 0.305, 0.325),
        ("ッ", "sokuon", None, 0.325, 0.325, 0.365), ("テ", "cv", "e", 0.365, 0.385, 0.435),
        ("ー", "long", "e", 0.435, 0.435, 0.51)]  # the engine's rising mora for a question
    assert timeline.duration == pytest.approx(0.61)
    assert timeline.source == "voicevox"
    assert [t.mora.bilabial_closure for t in timeline.morae] == [False, True, False, False, False, False, False]
    assert [t.mora.source_span for t in timeline.morae][:3] == [(0, 1), (1, 2), (2, 3)]
    assert timeline.morae[3].pitch == 0.0 and timeline.morae[1].pitch == 5.5
    assert [t.added for t in timeline.morae] == [False] * 6 + [True]


def test_voicevox_engine_rounding_and_options():
    timeline = timing_from_voicevox(copy.deepcopy(QUERY), upspeak=False)
    for t in timeline.morae:
        for value in (t.start, t.vowel_start, t.end):
            assert value * VOICEVOX_FRAME_RATE == pytest.approx(round(value * VOICEVOX_FRAME_RATE))
    assert timeline.morae[-1].mora.text == "テ"
    query = copy.deepcopy(QUERY)
    query.update(pauseLength=0.5, pauseLengthScale=2.0, speedScale=1.0)
    pause = [t for t in timing_from_voicevox(query, engine_rounding=False).morae if t.mora.kind == "pause"][0]
    assert pause.end - pause.start == pytest.approx(1.0)


def test_voicevox_n_and_file(tmp_path):
    query = {"accent_phrases": [{"moras": [mora("サ", "s", "a", 0.1, 0.05), mora("ン", None, "N", 0.1),
                                            mora("マ", "m", "a", 0.1, 0.05)], "accent": 1, "pause_mora": None}],
             "speedScale": 1.0, "prePhonemeLength": 0.0, "postPhonemeLength": 0.0}
    path = tmp_path / "q.json"
    path.write_text(json.dumps(query, ensure_ascii=False), encoding="utf-8")
    timeline = timing_from_voicevox(read_voicevox_query(str(path)), engine_rounding=False)
    assert [(t.mora.kind, t.mora.bilabial_closure) for t in timeline.morae] == [
        ("cv", False), ("hatsuon", True), ("cv", True)]


@pytest.mark.parametrize("change, message", [
    (lambda q: q.update(speedScale=0), "speedScale"),
    (lambda q: q["accent_phrases"][1]["moras"][0].update(vowel="x"), r"accent_phrases\[1\]\.moras\[0\].*'x'"),
    (lambda q: q["accent_phrases"][0]["moras"][1].update(vowel_length="long"), r"moras\[1\]: vowel_length"),
    (lambda q: q.pop("accent_phrases"), "accent_phrases"),
])
def test_voicevox_errors_name_the_field(change, message):
    query = copy.deepcopy(QUERY)
    change(query)
    with pytest.raises(HyojoError, match=message):
        timing_from_voicevox(query)


def test_voicevox_file_errors(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json", encoding="utf-8")
    with pytest.raises(HyojoError, match="bad.json: not JSON"):
        read_voicevox_query(str(bad))
    with pytest.raises(HyojoError, match="cannot read"):
        read_voicevox_query(str(tmp_path / "missing.json"))


# ---- .lab -------------------------------------------------------------------------------------

def test_lab_seconds():
    timeline = timing_from_lab(LAB_SECONDS, fps=24)
    assert rows(timeline) == LAB_EXPECTED
    assert timeline.duration == pytest.approx(0.9) and timeline.duration_frames == 22
    closures = [t.mora.text for t in timeline.morae if t.mora.bilabial_closure]
    assert closures == ["メ", "ッ", "パ"]
    assert [t.mora.consonant for t in timeline.morae][:4] == ["", "m", "", "ky"]


def test_lab_100ns_and_file(tmp_path):
    path = tmp_path / "a.lab"
    path.write_text(hts(LAB_SECONDS), encoding="utf-8")
    assert path.read_text().startswith("0 1000000 silB\n1000000 1500000 a")
    timeline = read_lab(str(path))
    assert rows(timeline) == LAB_EXPECTED
    # explicit units override the guess
    assert timing_from_lab("0 1 a\n1 2 i\n", units="seconds").duration == 2.0
    assert timing_from_lab("0 1 a\n1 2 i\n", units="100ns").duration == pytest.approx(2e-7)


def test_lab_full_context_and_pauses():
    text = ("0 2000000 xx^xx-sil+k=a/A:xx\n2000000 2500000 xx^sil-k+a=pau/A:1\n2500000 3500000 sil^k-a+pau=k/A:1\n"
            "3500000 4500000 k^a-pau+k=a/A:xx\n4500000 5000000 a^pau-k+a=sil/A:1\n"
            "5000000 6000000 pau^k-a+sil=xx/A:1\n6000000 7000000 k^a-sil+xx=xx/A:xx\n")
    timeline = timing_from_lab(text)
    assert [(t.mora.text, t.mora.kind) for t in timeline.morae] == [("カ", "cv"), ("、", "pause"), ("カ", "cv")]


@pytest.mark.parametrize("text, message", [
    ("0.0 0.1 k\n0.1 0.2 pau\n", r"line 1: consonant 'k' is followed by 'pau'"),
    ("0.0 0.1 a\n0.1 0.2 xq\n", r"line 2: unknown phoneme 'xq'"),
    ("0.0 0.2 a\n0.1 0.3 i\n", r"line 2: times .* overlap"),
    ("0.0 0.1\n", r"line 1: expected 'start end phoneme'"),
    ("0.0 0.1 a\n0.1 0.2 k\n", r"line 2: consonant 'k' ends the file"),
    ("", "no labels"),
])
def test_lab_errors_name_the_line(text, message):
    with pytest.raises(HyojoError, match=message):
        timing_from_lab(text, name="x.lab")


# ---- spans and the CLI --------------------------------------------------------------------------

def test_attach_spans():
    timeline = timing_from_lab(LAB_SECONDS)
    assert attach_spans(timeline, text_to_morae("あめ、きょーっぱん"))
    assert timeline.morae[3].mora.source_span == (3, 5)
    assert not attach_spans(timeline, text_to_morae("あめ"))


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


def test_voicevox_vowels_can_differ_from_spelling():
    # VOICEVOX says 映像 as エーゾー; the text's エイゾウ still pairs with it mora for mora
    query = {"accent_phrases": [{"moras": [mora("エ", None, "e", 0.1), mora("ー", None, "e", 0.1),
                                            mora("ゾ", "z", "o", 0.1, 0.05), mora("ー", None, "o", 0.1)],
                                 "accent": 1, "pause_mora": None}]}
    timeline = timing_from_voicevox(query)
    assert vowels([t.mora for t in timeline.morae]) == ["e", "e", "o", "o"]
    assert [t.mora.kind for t in timeline.morae] == ["vowel", "long", "cv", "long"]
    assert attach_spans(timeline, text_to_morae("エイゾウ"))
