"""What the benchmarks share: best-of timing and databases made from ../shared's ICT corpus."""
import os
import subprocess
import sys
import time

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MAKE_FACE_DB = os.path.join(os.path.dirname(REPO), "shared", "tools", "make_face_db.py")
sys.path.insert(0, os.path.join(REPO, "addon"))


def best_of(function, repeats):
    """Smallest wall time of `repeats` calls (the least disturbed run)."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        function()
        times.append(time.perf_counter() - t)
    return min(times)


def make_face_db(out, subjects, *extra):
    if not os.path.exists(MAKE_FACE_DB):
        sys.exit("bench: needs ../shared/tools/make_face_db.py")
    subprocess.run(["/usr/bin/python3", MAKE_FACE_DB, "--out", str(out), "--subjects", str(subjects), *extra],
                   check=True, capture_output=True)
    return str(out)


def write_docs_section(name, lines, doc="benchmarks.md"):
    """Replace (or append) the section between <!-- NAME --> markers in docs/DOC."""
    from hyojo.core.atomic import write_text_atomically
    path = os.path.join(REPO, "docs", doc)
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    begin, end = "<!-- %s -->" % name, "<!-- /%s -->" % name
    section = "\n".join([begin] + list(lines) + [end])
    if begin in text and end in text:
        text = text.split(begin)[0] + section + text.split(end, 1)[1]
    else:
        text = text.rstrip() + "\n\n" + section + "\n"
    write_text_atomically(path, text)


def subdivide(v, f):
    """Each triangle into four through its edge midpoints (the surface is unchanged)."""
    e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(e, axis=0, return_inverse=True)
    mid = inverse.reshape(3, -1).T + len(v)
    v2 = np.vstack([v, (v[unique[:, 0]] + v[unique[:, 1]]) / 2])
    a, b, c = f.T
    ab, bc, ca = mid.T
    return v2, np.vstack([np.c_[a, ab, ca], np.c_[ab, b, bc], np.c_[ca, bc, c], np.c_[ab, bc, ca]])
