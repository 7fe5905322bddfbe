"""Reading as said, on the whole JSUT basic5000 test set (4000 sentences with official kana).

/usr/bin/python3 bench/bench_reading.py [--write-docs] [--limit N] [--wrong FILE] [--heldout TSV]
Prints, per installed MeCab dictionary and for both modes (said, --spelling), the mora error
rate, sentence accuracy, refusals and lip-closure recall/precision (and Open JTalk's own reading,
with an oracle of the two, where `open-jtalk` is installed), the kinds of the places
read wrongly (default dictionary, as said), and the batch speed of `bin/hyojo morae --file`;
--heldout also scores the default dictionary on sentences kept out of the repository and out
of the tuning (bench/make_heldout_reading_corpus.py writes JSUT's 4001-5000); --write-docs puts
the tables into docs/speech.md.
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
from hyojo.core.speech.morae import segment  # noqa: E402
from hyojo.core.speech.reading_eval import ERROR_KINDS, read_corpus, score, score_readings  # noqa: E402
import openjtalk_reading  # noqa: E402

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


HEADER = ["| dictionary | mode | mora error | sentences exact | refused | with warnings | closure recall "
          "| closure precision |", "|---|---|---|---|---|---|---|---|"]


def row(name, spelling, result):
    r = result.to_dict()
    return "| %s | %s | %.2f%% | %.1f%% | %d | %d | %.2f%% | %.2f%% |" % (
        name, "spelling" if spelling else "said", PERCENT * r["mora_error_rate"],
        PERCENT * r["sentence_accuracy"], r["refused"], r["sentences_with_warnings"],
        PERCENT * r["closure_recall"], PERCENT * r["closure_precision"])


def kinds_line(result):
    """The places read wrongly, by kind (reading_eval.error_kind)."""
    total = sum(result.error_kinds.values())
    return "Places read wrongly (the first dictionary, as said): %d, of which %s." % (total, ", ".join(
        "%s %d" % (kind, result.error_kinds[kind]) for kind in ERROR_KINDS))


def open_jtalk_rows(sentences, ours):
    """Open JTalk's own reading (its NJD rules on NAIST-jdic) scored like ours, and how many
    sentences an oracle picking the better of the two per sentence would get exact."""
    if not openjtalk_reading.available():
        return [], ["", "(Open JTalk not installed: `sudo apt-get install open-jtalk open-jtalk-mecab-naist-jdic`)"]
    t0 = time.perf_counter()
    theirs = score_readings(sentences, [(segment(kana, strict=False), []) for kana in
                                        openjtalk_reading.read([s.text for s in sentences])])
    table = [row("Open JTalk (NAIST-jdic, its own rules)", False, theirs)]
    print(table[0], "(%.1f s)" % (time.perf_counter() - t0), flush=True)
    both_wrong = {w[0] for w in ours.wrong} & {w[0] for w in theirs.wrong}
    oracle = ("An oracle taking, sentence by sentence, whichever of Hyojo's reading and Open JTalk's is "
              "right would get %.1f%% exact (Hyojo alone %.1f%%, Open JTalk alone %.1f%%)." % (
                  PERCENT * (1 - len(both_wrong) / len(sentences)), PERCENT * ours.to_dict()["sentence_accuracy"],
                  PERCENT * theirs.to_dict()["sentence_accuracy"]))
    print(oracle)
    return table, ["", oracle]


def heldout(path):
    """The default dictionary, as said, on the held-out sentences (and Open JTalk's reading)."""
    sentences = read_corpus(path)
    main = dictionary.installed_dictionaries()[0]
    result = score(sentences, Options(dictionary=main.name))
    theirs, oracle = open_jtalk_rows(sentences, result)
    lines = ["%d held-out sentences (%s to %s, kept out of the repository):" % (
        len(sentences), sentences[0].key, sentences[-1].key), ""] + HEADER + [row(main.name, False, result)] + \
        theirs + ["", kinds_line(result)] + oracle
    print("\n".join(lines))
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-docs", action="store_true")
    parser.add_argument("--limit", type=int, default=None)
    parser.add_argument("--wrong", help="write the sentences read wrongly (default dictionary, said) as JSON")
    parser.add_argument("--heldout", help="a TSV of held-out sentences to score as well")
    args = parser.parse_args()
    sentences = read_corpus(CORPUS, args.limit)
    rows, kinds, ours = list(HEADER), "", None
    for d in dictionary.installed_dictionaries():
        for spelling in (False, True):
            t0 = time.perf_counter()
            result = score(sentences, Options(spelling=spelling, dictionary=d.name))
            rows.append(row(d.name, spelling, result))
            print(rows[-1], "(%.1f s)" % (time.perf_counter() - t0), flush=True)
            if d == dictionary.installed_dictionaries()[0] and not spelling:
                kinds, ours = kinds_line(result), result
                if args.wrong:
                    with open(args.wrong, "w", encoding="utf-8") as f:
                        json.dump(result.wrong, f, ensure_ascii=False, indent=0)
    theirs, oracle = open_jtalk_rows(sentences, ours)
    rows += theirs
    print(kinds)
    load = os.getloadavg()[0]  # a busy machine slows the batch: say how busy it was
    speed = batch_speed(sentences)
    lines = ["%d JSUT basic5000 sentences (`make bench-reading`):" % len(sentences), ""] + rows + [
        "", kinds] + oracle + ["",
        "`bin/hyojo morae --file` on the same sentences: %.0f lines/s, start-up included (load average "
        "%.1f on %d cores when measured)." % (speed, load, os.cpu_count())]
    print(lines[-1])
    held = heldout(args.heldout) if args.heldout else None
    if args.write_docs:
        write_docs_section("bench-reading", lines, doc="speech.md")
        if held:
            write_docs_section("bench-reading-heldout", held, doc="speech.md")


if __name__ == "__main__":
    main()
