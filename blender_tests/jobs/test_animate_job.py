"""hyojo.jobs.animate_job, as the demo pipeline runs it at small size: sample database -> model ->
a new face says a word -> MP4 with sound and a contact sheet, all through bin/hyojo (real
headless Blender, real EEVEE renders)."""
import json
import os
import shutil
import struct
import subprocess
import sys
import wave

import numpy as np
import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HYOJO = os.path.join(REPO, "bin", "hyojo")

if "bpy" in sys.modules:
    pytest.skip("starts its own Blender processes; run from plain Python", allow_module_level=True)
if not shutil.which("blender") or not shutil.which("ffprobe"):
    pytest.skip("needs blender and ffmpeg", allow_module_level=True)


def run(*args):
    r = subprocess.run([HYOJO, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-3000:]
    return r


def frame(path, index, width, height):
    raw = subprocess.run(["ffmpeg", "-v", "error", "-i", str(path), "-vf", r"select=eq(n\,%d)" % index,
                          "-vframes", "1", "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                         capture_output=True, check=True).stdout
    return np.frombuffer(raw, np.uint8).reshape(height, width, 3).astype(float)


def png_size(path):
    with open(path, "rb") as f:
        header = f.read(24)
    return struct.unpack(">II", header[16:24])


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("clip")
    run("sample-db", "--out", str(tmp / "db"), "--subjects", "4", "--new-faces", "1")
    run("build-model", "--db", str(tmp / "db"), "--out", str(tmp / "m.hyojo"), "--quiet")
    wav = tmp / "voice.wav"
    with wave.open(str(wav), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(24000)
        w.writeframes(b"\0\0" * 24000)
    r = run("animate", "--model", str(tmp / "m.hyojo"), "--face", str(tmp / "db" / "new_faces" / "s004.obj"),
            "--text", "あまい", "--wav", str(wav), "--render", str(tmp / "clip.mp4"),
            "--contact-sheet", str(tmp / "sheet.png"), "--out", str(tmp / "scene.blend"),
            "--resolution", "160x120", "--samples", "4", "--captions")
    (tmp / "animate.log").write_text(r.stderr, encoding="utf-8")
    return tmp, json.loads(r.stdout)


def test_mp4_has_every_frame_and_the_voice(clip):
    tmp, summary = clip
    probe = json.loads(subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_streams", "-of", "json",
                                       str(tmp / "clip.mp4")], capture_output=True, text=True, check=True).stdout)
    video = next(s for s in probe["streams"] if s["codec_type"] == "video")
    assert video["codec_name"] == "h264" and (video["width"], video["height"]) == (160, 120)
    first, last = summary["frames"]
    assert int(video["nb_read_frames"]) == last - first + 1
    assert any(s["codec_type"] == "audio" for s in probe["streams"])
    assert (tmp / "scene.blend").exists()


def test_open_vowel_moves_the_mouth_not_the_forehead(clip):
    tmp, summary = clip
    first = summary["frames"][0]
    open_vowel = summary["mora_frames"][0] - first  # あ
    neutral = frame(tmp / "clip.mp4", 0, 160, 120)
    vowel = frame(tmp / "clip.mp4", open_vowel, 160, 120)
    diff = np.abs(vowel - neutral).mean(axis=2)
    mouth = diff[66:96, 56:104].mean()     # below the image centre: the mouth
    forehead = diff[8:30, 56:104].mean()
    assert mouth > 2.0 and mouth > 5 * forehead, (mouth, forehead)


def test_contact_sheet_has_one_tile_per_mora(clip):
    tmp, summary = clip
    assert summary["tiles"] == summary["morae"] == 3  # あ ま い
    columns, rows = summary["grid"]
    assert png_size(tmp / "sheet.png") == (columns * 160, rows * 120)


def test_one_clip_per_script_line_and_failures_named(clip):
    tmp, _ = clip
    script = tmp / "lines.txt"
    script.write_text("だいがく\n[expression frown 0.5]\n[expression smile_open 0.5]\n", encoding="utf-8")
    r = subprocess.run([HYOJO, "animate", "--model", str(tmp / "m.hyojo"), "--face",
                        str(tmp / "db" / "new_faces" / "s004.obj"), "--script", str(script), "--each-line",
                        "--out-dir", str(tmp / "clips")], capture_output=True, text=True)
    assert r.returncode == 3, r.stderr
    result = json.loads(r.stdout)
    assert [c["line"] for c in result["clips"]] == [1, 3]
    assert [f["line"] for f in result["failed"]] == [2] and "frown" in result["failed"][0]["error"]
    assert sorted(os.listdir(tmp / "clips")) == ["001.blend", "003.blend"]
    assert "line 2 failed" in r.stderr


def test_rendering_says_frames_done_seconds_a_frame_and_time_left(clip):
    tmp, summary = clip
    log = (tmp / "animate.log").read_text(encoding="utf-8")
    first, last = summary["frames"]
    frames = last - first + 1
    assert "animate: clip: frame 1/%d, " % frames in log and "animate: clip: frame %d/%d, " % (frames, frames) in log
    assert " s a frame, " in log and " left" in log
    assert "animate: contact sheet: frame 3/3, " in log
