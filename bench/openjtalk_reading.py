"""Open JTalk's text analysis as a reader to compare with Hyojo's (bench_reading.py).

Debian's `open-jtalk` reads text with MeCab and NAIST-jdic (`open-jtalk-mecab-naist-jdic`) and then
its own NJD rules: long vowels, particles, numbers with their counters, accent phrases. That is the
front end of most Japanese speech synthesis, so it is the reader to beat. Its program only runs
with a voice, and Debian ships none: `write_silent_voice` writes the smallest voice the HTS engine
loads (one state, one-dimensional streams, no trees), which makes no usable sound but lets the
program print its text analysis (-ot), whose pronunciation field is what is scored here.
"""
import os
import shutil
import struct
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor

OPEN_JTALK = "open_jtalk"
DICTIONARY = "/var/lib/mecab/dic/open-jtalk/naist-jdic"
PRONUNCIATION_FIELD = 9  # surface, 6 part-of-speech and inflection fields, base form, reading, pronunciation
NJD_FIELDS = 13
PARALLEL = 4  # one process a sentence: Open JTalk reads only the first line of its input


def available():
    return shutil.which(OPEN_JTALK) is not None and os.path.exists(os.path.join(DICTIONARY, "sys.dic"))


def write_silent_voice(path):
    """An .htsvoice with one state: a duration pdf, one window, and a mel-cepstrum and an MSD log-F0
    stream of one coefficient each (mean 0, variance 1), laid out as HTS_ModelSet_load reads it.
    Without the GV-off context and the stream options Open JTalk crashes on loading it."""
    one_pdf = struct.pack("<I", 1)
    blobs = [("duration", one_pdf + struct.pack("<2f", 5.0, 1.0)), ("window", b"1 1.0\n"),
             ("mcp", one_pdf + struct.pack("<2f", 0.0, 1.0)), ("lf0", one_pdf + struct.pack("<3f", 0.0, 1.0, 0.0))]
    data, where = b"", {}
    for name, blob in blobs:
        where[name] = "%d-%d" % (len(data), len(data) + len(blob) - 1)
        data += blob
    header = "\n".join([
        "[GLOBAL]", "HTS_VOICE_VERSION:1.0", "SAMPLING_FREQUENCY:8000", "FRAME_PERIOD:400", "NUM_STATES:1",
        "NUM_STREAMS:2", "STREAM_TYPE:MCP,LF0", "FULLCONTEXT_FORMAT:HTS_TTS_JPN", "FULLCONTEXT_VERSION:1.0",
        'GV_OFF_CONTEXT:"*-sil+*","*-pau+*"', "COMMENT:silent; for Open JTalk's text analysis only",
        "[STREAM]", "VECTOR_LENGTH[MCP]:1", "VECTOR_LENGTH[LF0]:1", "IS_MSD[MCP]:0", "IS_MSD[LF0]:1",
        "NUM_WINDOWS[MCP]:1", "NUM_WINDOWS[LF0]:1", "USE_GV[MCP]:0", "USE_GV[LF0]:0",
        "OPTION[MCP]:ALPHA=0.42", "OPTION[LF0]:",  # Open JTalk reads both options
        "[POSITION]", "DURATION_PDF:" + where["duration"], "STREAM_WIN[MCP]:" + where["window"],
        "STREAM_WIN[LF0]:" + where["window"], "STREAM_PDF[MCP]:" + where["mcp"], "STREAM_PDF[LF0]:" + where["lf0"],
        "[DATA]", ""])
    with open(path, "wb") as f:
        f.write(header.encode("ascii") + data)


def _pronunciation(text, voice, folder, k):
    source, trace = os.path.join(folder, "%d.txt" % k), os.path.join(folder, "%d.trace" % k)
    with open(source, "w", encoding="utf-8") as f:
        f.write(text.replace("\n", " ") + "\n")
    subprocess.run([OPEN_JTALK, "-x", DICTIONARY, "-m", voice, "-ot", trace, source], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)
    with open(trace, encoding="utf-8") as f:
        analysis = f.read().split("[Text analysis result]", 1)[-1].split("[Output label]", 1)[0]
    words = [line.split(",") for line in analysis.strip().splitlines()]
    # ’ marks a devoiced vowel; 、 is Open JTalk's pause (for 。 too)
    return "".join(w[PRONUNCIATION_FIELD] for w in words if len(w) >= NJD_FIELDS).replace("’", "")


def read(texts):
    """Open JTalk's pronunciation (katakana, 、 for pauses) of each text."""
    with tempfile.TemporaryDirectory() as folder:
        voice = os.path.join(folder, "silent.htsvoice")
        write_silent_voice(voice)
        with ThreadPoolExecutor(PARALLEL) as pool:
            return list(pool.map(lambda kt: _pronunciation(kt[1], voice, folder, kt[0]), enumerate(texts)))
