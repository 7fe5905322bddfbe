"""Peak memory of registering one scan: a simulated range scan of the face pack (~75k points),
subdivided to ~290k and ~1.15M points, each registered in a fresh process whose peak resident set
(VmHWM) is read after the registration. Prints the peak, the growth over the process's size before
registering, and bytes per scan point; --write-docs puts the table in docs/benchmarks.md.
`--subdivisions 0 1 --json` (the test's use) measures only those sizes and prints JSON."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import subdivide, write_docs_section  # noqa: E402

GIB = 1024 ** 3


def _status_kib(field):
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError("no %s in /proc/self/status" % field)


def measure(db, scan_npz):
    """In this (fresh) process: register the scan in `scan_npz` onto the database's template; prints
    {points, before, peak} in bytes."""
    from hyojo import native
    from hyojo.core.meshio import read_mesh
    from hyojo.core.scan.registration import read_landmarks
    template = read_mesh(os.path.join(db, "template.obj"))
    tnames, tpoints, tunits = read_landmarks(os.path.join(db, "template.landmarks.json"))
    names, points, units = read_landmarks(os.path.join(db, "s000", "a.landmarks.json"))
    scan = np.load(scan_npz)
    v, f = scan["vertices"], scan["faces"]
    offsets = np.arange(0, f.size + 1, 3, dtype=np.int32)
    options = native.load().RegistrationOptions(template_units=tunits, scan_units=units)
    before = _status_kib("VmRSS") * 1024
    result = native.load().register_scan(template.vertices, template.face_offsets, template.face_indices, tnames,
                                         tpoints, v, offsets, f.ravel(), None, names, points, options)
    assert np.isfinite(result["vertices"]).all()
    print(json.dumps({"points": int(len(v)), "before": before, "peak": _status_kib("VmHWM") * 1024}))


def run(db, subdivisions):
    """One fresh process per size: [{points, before, peak}, ...]."""
    from hyojo.core.meshio import read_mesh
    scan = read_mesh(os.path.join(db, "s000", "a.obj"))
    v, f = scan.vertices.astype(np.float64), scan.face_indices.reshape(-1, 3)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for level in range(max(subdivisions) + 1):
            if level in subdivisions:
                path = os.path.join(tmp, "scan%d.npz" % level)
                np.savez(path, vertices=v.astype(np.float32), faces=f.astype(np.int32))
                out = subprocess.run([sys.executable, os.path.abspath(__file__), "--measure", db, path],
                                     check=True, capture_output=True, text=True).stdout
                rows.append(json.loads(out.strip().splitlines()[-1]))
            if level < max(subdivisions):
                v, f = subdivide(v, f)
    return rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--measure", nargs=2, metavar=("DB", "SCAN_NPZ"))
    parser.add_argument("--db", help="a scan database (default: one subject drawn from the face pack)")
    parser.add_argument("--subdivisions", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--write-docs", action="store_true")
    args = parser.parse_args()
    if args.measure:
        return measure(*args.measure)
    with tempfile.TemporaryDirectory() as tmp:
        db = args.db
        if db is None:
            from hyojo.core.sample.sample_database import write_sample_database
            db = write_sample_database(os.path.join(tmp, "db"), 1, 0, kind="scan")
        rows = run(db, args.subdivisions)
    if args.json:
        print(json.dumps(rows))
        return
    lines = ["| scan points | process before registering | peak | growth | bytes per point of growth |",
             "|---:|---:|---:|---:|---:|"]
    for r in rows:
        growth = r["peak"] - r["before"]
        lines.append("| %d | %.2f GiB | %.2f GiB | %.2f GiB | %.0f |" % (r["points"], r["before"] / GIB, r["peak"] / GIB,
                                                                      growth / GIB, growth / r["points"]))
    print("\n".join(lines))
    if args.write_docs:
        write_docs_section("scan memory bench", lines)


main()
