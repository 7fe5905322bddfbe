"""bin/hyojo speak (hyojo.cli_speak): a WAV said by espeak-ng and its mora timing as JSON."""
import argparse
import json

import pytest

from hyojo import cli_speak
from hyojo.core.errors import HyojoError
from hyojo.core.speech import voice


def parse(*argv):
    p = argparse.ArgumentParser()
    cli_speak.add_parser(p.add_subparsers(dest="command"))
    return p.parse_args(["speak", *argv])


def test_speak_writes_the_wav_and_its_timing(tmp_path, capsys):
    wav, timing = tmp_path / "line.wav", tmp_path / "line.json"
    args = parse("アメリカ、イタリア", "--out", str(wav), "--timing", str(timing), "--rate", "140", "--pitch", "60",
                 "--fps", "30")
    args.run(args)
    assert "speak: wrote %s" % wav in capsys.readouterr().err
    samples, rate = voice.read_wav(wav)
    data = json.loads(timing.read_text())
    assert data["source"] == "espeak-ng" and data["rate"] == 140 and data["pitch"] == 60 and data["fps"] == 30
    assert [m["text"] for m in data["morae"]] == list("アメリカ、イタリア")
    assert data["duration"] == pytest.approx(len(samples) / rate, abs=1e-5)
    assert data["morae"][-1]["end"] <= data["duration"]
    assert all(m["start"] <= m["vowel_start"] <= m["end"] for m in data["morae"])


def test_speak_errors_name_the_field(tmp_path):
    args = parse("アメリカ", "--out", str(tmp_path / "x.wav"), "--rate", "20")
    with pytest.raises(HyojoError, match="voice rate must be 80-450"):
        args.run(args)
    assert not (tmp_path / "x.wav").exists()
    args = parse("アメリカ", "--out", str(tmp_path / "x.wav"), "--espeak-voice", "nosuchvoice")
    with pytest.raises(HyojoError, match="no voice 'nosuchvoice'"):
        args.run(args)


def test_morae_audio_prints_the_aligned_timing(tmp_path, capsys):
    from hyojo import cli_morae
    from hyojo.core.speech import known_signals
    from hyojo.core.speech.morae import text_to_morae
    text = "だいがくでにほんごをべんきょうしています"
    samples, rate, truth = known_signals.make_recording(text_to_morae(text), known_signals.CONDITIONS[0])
    wav = tmp_path / "take.wav"
    voice.write_wav(wav, samples, rate)
    p = argparse.ArgumentParser()
    cli_morae.add_parser(p.add_subparsers(dest="command"))
    args = p.parse_args(["morae", text, "--audio", str(wav)])
    args.run(args)
    out = json.loads(capsys.readouterr().out)
    assert out["source"] == "recording" and out["audio"] == str(wav)
    assert out["alignment"]["confidence"] >= 0.26
    starts = [m["start"] for m in out["morae"] if m["kind"] != "pause"]
    assert max(abs(a - b) for a, b in zip(starts, truth)) < 0.06
    args = p.parse_args(["morae", "--audio", str(wav)])
    with pytest.raises(HyojoError, match="--audio finds TEXT"):
        args.run(args)
