"""bin/hyojo animate --voice espeak and --audio, through headless Blender: espeak-ng's WAV is
written beside the scene and keyed in its timing; the same WAV as a recording is found again at
the same frames; a recording of other words is refused."""
import json
import os
import shutil
import subprocess
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HYOJO = os.path.join(REPO, "bin", "hyojo")

if "bpy" in sys.modules:
    pytest.skip("starts its own Blender processes; run from plain Python", allow_module_level=True)
if not shutil.which("blender"):
    pytest.skip("needs blender", allow_module_level=True)


def run(*args, code=0):
    r = subprocess.run([HYOJO, *args], capture_output=True, text=True)
    assert r.returncode == code, r.stderr[-3000:]
    return r


@pytest.fixture(scope="module")
def face(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("voice")
    run("sample-db", "--out", str(tmp / "db"), "--subjects", "4", "--new-faces", "1")
    run("build-model", "--db", str(tmp / "db"), "--out", str(tmp / "m.hyojo"), "--quiet")
    return tmp, ["--model", str(tmp / "m.hyojo"), "--face", str(tmp / "db" / "new_faces" / "s004.obj")]


def test_voice_then_the_same_wav_as_a_recording(face):
    tmp, model = face
    text = "きょうは、いいてんきですね"
    spoken = json.loads(run("animate", *model, "--text", text, "--voice", "espeak", "--voice-rate", "150",
                            "--out", str(tmp / "spoken.blend")).stdout)
    wav = tmp / "spoken_voice.wav"
    assert spoken["wav"] == [str(wav)] and wav.exists()
    aligned = json.loads(run("animate", *model, "--text", text, "--audio", str(wav),
                             "--out", str(tmp / "aligned.blend")).stdout)
    (report,) = aligned["alignment"]
    assert report["confidence"] > 0.5
    assert len(aligned["mora_frames"]) == len(spoken["mora_frames"])
    assert max(abs(a - b) for a, b in zip(aligned["mora_frames"], spoken["mora_frames"])) <= 1
    r = run("animate", *model, "--text", "しんかんせんのきっぷをかいました", "--audio", str(wav),
            "--out", str(tmp / "wrong.blend"), code=1)
    assert "does not match the text" in r.stderr or "cannot be the same line" in r.stderr
    assert not (tmp / "wrong.blend").exists()


def test_script_lines_each_get_their_voice(face, tmp_path):
    _tmp, model = face
    script = tmp_path / "lines.txt"
    script.write_text("大学\nアメリカ\n[expression smile_open 0.5]\n", encoding="utf-8")
    summary = json.loads(run("animate", *model, "--script", str(script), "--voice", "espeak",
                             "--out", str(tmp_path / "clip.blend")).stdout)
    assert summary["utterances"] == 3
    assert summary["wav"] == [str(tmp_path / "clip_voice" / "line_001.wav"),
                              str(tmp_path / "clip_voice" / "line_002.wav")]
    r = run("animate", *model, "--script", str(script), "--voice", "espeak", "--rate", "8",
            "--out", str(tmp_path / "x.blend"), code=2)
    assert "--voice-rate" in r.stderr
