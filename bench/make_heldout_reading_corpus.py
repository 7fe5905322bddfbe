"""Write the held-out reading corpus: JSUT basic5000 sentences 4001-5000 with their official kana,
in the TSV form of blender_tests/data/jsut_basic5000 (id, text, kana with prosody marks).

/usr/bin/python3 bench/make_heldout_reading_corpus.py KATAKANA_YAML TEXT_TXT OUT_TSV
KATAKANA_YAML is e2e_symbol/katakana.yaml of github.com/sarulab-speech/jsut-label (commit 1978271),
TEXT_TXT is basic5000_modified_openjtalk.txt of github.com/Hiroshiba/jsut_hiho (first line of each
block is the sentence). Both are CC BY-SA (see blender_tests/data/jsut_basic5000/LICENCE.txt); the
output is kept out of the repository so that no rule is tuned on it.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_common  # noqa: E402,F401  (puts the add-on on the path)
from hyojo.core.atomic import write_text_atomically  # noqa: E402

FIRST_HELD_OUT = 4001


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__.strip().splitlines()[2])
    katakana, text, out = sys.argv[1:]
    with open(katakana, encoding="utf-8") as f:
        kana = dict(line.rstrip("\n").split(": ", 1) for line in f if ": " in line)
    with open(text, encoding="utf-8") as f:
        blocks = [b.splitlines() for b in f.read().strip().split("\n\n")]
    rows = []
    for number, block in enumerate(blocks, 1):
        key = "BASIC5000_%04d" % number
        if number >= FIRST_HELD_OUT:
            if key not in kana:
                sys.exit("%s: no kana for %s" % (katakana, key))
            rows.append("%s\t%s\t%s" % (key, block[0].strip(), kana[key].strip()))
    write_text_atomically(out, "\n".join(rows) + "\n")
    print("%s: %d sentences" % (out, len(rows)))


if __name__ == "__main__":
    main()
