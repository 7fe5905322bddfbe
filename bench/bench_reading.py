"""Reading as said, on the whole JSUT basic5000 test set (4000 sentences with official kana).

/usr/bin/python3 bench/bench_reading.py [--write-docs] [--limit N] [--wrong FILE]
Prints, per installed MeCab dictionary and for both modes (said, --spelling), the mora error
rate, sentence accuracy, refusals and lip-closure recall/precision, and the batch speed of
`bin/hyojo morae --file`; --write-docs puts the table into docs/speech.md.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import REPO, write_docs_section  # noqa: E402
from hyojo.core.speech import dictionary  # noqa: E402
from hyojo.core.speech.kana import Options  # noqa: E402
from hyojo.core.speech.reading_eval import read_corpus, score  # noqa: E402

CORPUS = os.path.join(REPO, "blender_tests", "data", "jsut_basic5000", "basic5000_kana.tsv")
PERCENT = 100.0


def batch_speed(sentences):
    """Lines per second of `bin/hyojo morae --file` over the sentences, start-up included."""
    with tempfile.NamedTemporaryFile("w", suffix=".txt", encoding="utf-8", delete=False) as f:
        f.write("\n".join(s.text for s in sentences) + "\n")
    t0 = time.perf_counter()
    subprocess.run([os.path.join(REPO, "bin", "hyojo"), "morae", "--file", f.name], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    seconds = time.perf_counter() - t0
    os.unlink(f.name)
    return len(sentences) / seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-docs", action="store_true")
    parser.add_argument("--limit", type=int, default=None)
    parser.add_argument("--wrong", help="write the sentences read wrongly (default dictionary, said) as JSON")
    args = parser.parse_args()
    sentences = read_corpus(CORPUS, args.limit)
    rows = ["| dictionary | mode | mora error | sentences exact | refused | with warnings | closure recall "
            "| closure precision |", "|---|---|---|---|---|---|---|---|"]
    for d in dictionary.installed_dictionaries():
        for spelling in (False, True):
            t0 = time.perf_counter()
            result = score(sentences, Options(spelling=spelling, dictionary=d.name))
            r = result.to_dict()
            rows.append("| %s | %s | %.2f%% | %.1f%% | %d | %d | %.2f%% | %.2f%% |" % (
                d.name, "spelling" if spelling else "said", PERCENT * r["mora_error_rate"],
                PERCENT * r["sentence_accuracy"], r["refused"], r["sentences_with_warnings"],
                PERCENT * r["closure_recall"], PERCENT * r["closure_precision"]))
            print(rows[-1], "(%.1f s)" % (time.perf_counter() - t0), flush=True)
            if args.wrong and d == dictionary.installed_dictionaries()[0] and not spelling:
                with open(args.wrong, "w", encoding="utf-8") as f:
                    json.dump(result.wrong, f, ensure_ascii=False, indent=0)
    speed = batch_speed(sentences)
    lines = ["%d JSUT basic5000 sentences (`make bench-reading`):" % len(sentences), ""] + rows + [
        "", "`bin/hyojo morae --file` on the same sentences: %.0f lines/s, start-up included." % speed]
    print(lines[-1])
    if args.write_docs:
        write_docs_section("bench-reading", lines, doc="speech.md")


if __name__ == "__main__":
    main()
