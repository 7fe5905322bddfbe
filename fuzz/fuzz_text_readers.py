"""A mutation fuzzer for the Python text readers: clip scripts, SRT subtitles, .lab labels and
VOICEVOX queries, as text and (one input in 16) as files with bytes flipped. They are pure Python, so libFuzzer's coverage cannot see into them, and their
one way to fail is an exception that is not HyojoError (a traceback for the user) or a slow
input; random mutations of real files, with the tokens their parsers branch on, find both.

usage: fuzz_text_readers.py SECONDS [CRASH_DIR]   prints executions; exit 1 on a failure
"""
import json
import os
import random
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "addon"))

from hyojo.core.errors import HyojoError  # noqa: E402
from hyojo.core.speech import script, timing  # noqa: E402

SEEDS = {
    "script": "# a clip\n0.5 だいがく\n[expression smile_open 1.5]\nアメリカ [smile 0.4]\n[rate 8] キネクト\n",
    "srt": "1\n00:00:01,000 --> 00:00:02,500\nこんにちは [smile 0.5]\n\n2\n00:00:03,000 --> 00:00:04,000\n"
           "<i>さよなら</i>\n",
    "lab": "0.0 0.1 sil\n0.1 0.15 k\n0.15 0.3 a\n0.3 0.4 N\n0.4 0.5 cl\n0.5 0.55 t\n0.55 0.7 o:\n0.7 0.8 pau\n"
           "0.8 0.9 i\n0.9 1.0 sil\n",
    "lab100ns": "0 1000000 sil\n1000000 1500000 ky\n1500000 3000000 a\n3000000 4000000 silE\n",
    "voicevox": json.dumps({"accent_phrases": [{"moras": [
        {"text": "コ", "consonant": "k", "consonant_length": 0.05, "vowel": "o", "vowel_length": 0.1, "pitch": 5.5},
        {"text": "ン", "consonant": None, "consonant_length": None, "vowel": "N", "vowel_length": 0.08, "pitch": 5.6}],
        "accent": 1, "pause_mora": {"text": "、", "consonant": None, "consonant_length": None, "vowel": "pau",
                                    "vowel_length": 0.3, "pitch": 0}, "is_interrogative": True}],
        "speedScale": 1.2, "prePhonemeLength": 0.1, "postPhonemeLength": 0.1, "pauseLength": None,
        "pauseLengthScale": 1.0}),
}
# What the parsers branch on: signs, exponents, separators, brackets, huge and odd numbers.
TOKENS = ["-", "+", "e308", "1e25", "nan", "inf", "0", "99999999", ".", ":", ",", "-->", "[", "]", "{", "}",
          '"', "null", "true", "\n", "\r\n", "\n\n", " ", "\t", "[smile ", "[rate ", "[expression ", "ー", "ッ",
          "pau", "sil", "N", "cl", "a:", "ky", "-1", "0.0000001", "1e-300", "\\u", "\x00", "\ufeff"]


def mutate(text, rng):
    out = text
    for _ in range(rng.randint(1, 6)):
        pos = rng.randint(0, len(out))
        op = rng.random()
        if op < 0.4:
            out = out[:pos] + rng.choice(TOKENS) + out[pos:]
        elif op < 0.6:
            out = out[:pos] + out[pos + rng.randint(1, 8):]
        elif op < 0.8 and out:
            k = rng.randrange(len(out))
            out = out[:k] + chr(rng.randint(0, 0x3100)) + out[k + 1:]
        else:
            a = rng.randint(0, len(out))
            out = out[:pos] + out[a:a + rng.randint(1, 40)] + out[pos:]
    return out


def read(kind, text):
    if kind == "script":
        return script.parse_text_script(text, "fuzz.txt")
    if kind == "srt":
        return script.parse_srt(text, "fuzz.srt")
    if kind.startswith("lab"):
        return timing.timing_from_lab(text, 24, name="fuzz.lab")
    try:
        query = json.loads(text)
    except (ValueError, RecursionError):
        return None  # read_voicevox_query refuses these with a message
    return timing.timing_from_voicevox(query, 24, name="fuzz.json")


EXTENSIONS = {"script": ".txt", "srt": ".srt", "lab": ".lab", "lab100ns": ".lab", "voicevox": ".json"}


def read_file(kind, text, rng, folder):
    """The readers users call, from a file: the text's UTF-8 with a few bytes flipped (a file saved
    in another encoding, a BOM, a cut character), so decoding is fuzzed too."""
    data = bytearray(text.encode("utf-8", "surrogatepass"))
    for _ in range(rng.randint(0, 3)):
        if data:
            data[rng.randrange(len(data))] = rng.randrange(256)
    path = os.path.join(folder, "fuzz" + EXTENSIONS[kind])
    with open(path, "wb") as f:
        f.write(bytes(data))
    if kind in ("script", "srt"):
        return script.read_script(path)
    if kind.startswith("lab"):
        return timing.read_lab(path, 24)
    return timing.timing_from_voicevox(timing.read_voicevox_query(path), 24, name=path)


def main(seconds, crash_dir):
    rng = random.Random(int(os.environ.get("FUZZ_SEED", "1")))
    counts, failures, deadline = {k: 0 for k in SEEDS}, 0, time.monotonic() + seconds
    pools = {k: [v] for k, v in SEEDS.items()}
    scratch = tempfile.mkdtemp(prefix="hyojo-fuzz-text-")
    while time.monotonic() < deadline:
        kind = rng.choice(list(SEEDS))
        text = mutate(rng.choice(pools[kind]), rng)
        start = time.process_time()  # CPU time: a loaded machine must not make an input look slow
        try:
            if counts[kind] % 16 == 15:  # one in 16 through the file readers (slower: a file each)
                read_file(kind, text, rng, scratch)
            else:
                read(kind, text)
            if len(pools[kind]) < 200:
                pools[kind].append(text)  # inputs that read are mutated further
        except HyojoError:
            pass
        except Exception as error:  # noqa: BLE001 - anything else is a traceback for the user
            failures += 1
            path = os.path.join(crash_dir, "crash-text-%s-%d.txt" % (kind, failures))
            with open(path, "w", encoding="utf-8", errors="surrogatepass") as f:
                f.write(text)
            print("fuzz: text_readers: %s reader raised %s: %s (input kept as %s)"
                  % (kind, type(error).__name__, error, path))
        if time.process_time() - start > 1.0:
            failures += 1
            print("fuzz: text_readers: %s reader took %.1f s of CPU on one input" % (kind, time.process_time() - start))
        counts[kind] += 1
    shutil.rmtree(scratch, ignore_errors=True)
    total = sum(counts.values())
    print("fuzz: text_readers: %d executions in %g s (%s), %d failures"
          % (total, seconds, ", ".join("%s %d" % kv for kv in counts.items()), failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(float(sys.argv[1]) if len(sys.argv) > 1 else 60, sys.argv[2] if len(sys.argv) > 2 else "."))
