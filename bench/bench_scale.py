"""make bench-scale: mesh databases of 10, 40, 100 and 400 subjects to a model, with time and peak memory.

One sample database of the largest size is written to a temporary folder (the face pack's people,
bin/hyojo sample-db, seed 0; person k is the same in every size), each smaller one is its first
subjects (a manifest of them beside links to their folders), and each size is loaded and built in a
fresh process, so its peak resident memory (Linux's VmHWM) is its own. With --write-docs the table
and a plot (docs/images/benchmarks/scale.svg, written by hand: no plotting library needed) go into
docs/benchmarks.md. Nothing is kept in the repository but those.
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import REPO, write_docs_section  # noqa: E402

SIZES = (10, 40, 100, 400)
TARGET_SECONDS, TARGET_GIB = 60.0, 4.0  # the 400-subject database on 2 cores
PLOT = os.path.join("images", "benchmarks", "scale.svg")


def peak_gib():
    with open("/proc/self/status") as fh:
        kib = next(int(line.split()[1]) for line in fh if line.startswith("VmHWM:"))
    return kib / 2 ** 20


def measure(db):
    """In this (fresh) process: load the database, build the model; print one JSON line."""
    from hyojo.core.model.database import load_database
    from hyojo.core.model.model import build_model
    t = time.perf_counter()
    loaded = load_database(db)
    load_seconds = time.perf_counter() - t
    t = time.perf_counter()
    model = build_model(loaded)
    build_seconds = time.perf_counter() - t
    usage = resource.getrusage(resource.RUSAGE_SELF)
    print(json.dumps({"subjects": len(loaded.subjects), "meshes": len(loaded.expressions) + len(loaded.subjects),
                      "load_s": load_seconds, "build_s": build_seconds, "peak_gib": peak_gib(),
                      "cpu_s": usage.ru_utime + usage.ru_stime, "components": model._m.components}))


def subset(full, out, subjects):
    """A database of the first `subjects` people of `full`: its manifest cut, the rest linked."""
    with open(os.path.join(full, "manifest.json"), encoding="utf-8") as fh:
        manifest = json.load(fh)
    manifest["subjects"] = manifest["subjects"][:subjects]
    os.makedirs(out)
    for name in os.listdir(full):
        if name != "manifest.json" and (not name.startswith("s") or name in {s["id"] for s in manifest["subjects"]}):
            os.symlink(os.path.join(full, name), os.path.join(out, name))
    with open(os.path.join(out, "manifest.json"), "w", encoding="utf-8") as fh:
        json.dump(manifest, fh)
    return out


def load_average():
    with open("/proc/loadavg") as fh:
        return float(fh.read().split()[0])


def plot_svg(rows):
    """Time and peak memory against subjects, log-log, as a hand-written SVG."""
    import math
    width, height, left, right, top, bottom = 640, 360, 70, 70, 30, 50
    xs = [r["subjects"] for r in rows]
    total = [r["load_s"] + r["build_s"] for r in rows]
    memory = [r["peak_gib"] for r in rows]

    def axis(values, lo_pad=0.7, hi_pad=1.4):
        lo, hi = math.log10(min(values) * lo_pad), math.log10(max(values) * hi_pad)
        return lambda v: (math.log10(v) - lo) / (hi - lo)

    fx, ft, fm = axis(xs, 0.8, 1.25), axis(total + [TARGET_SECONDS]), axis(memory + [TARGET_GIB])
    px = lambda v: left + fx(v) * (width - left - right)  # noqa: E731
    py = lambda f: height - bottom - f * (height - top - bottom)  # noqa: E731
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">'
           % (width, height), '<rect width="100%" height="100%" fill="white"/>',
           '<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#888"/>'
           % (left, top, width - left - right, height - top - bottom)]
    for x in xs:
        out.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#ddd"/>' % (px(x), top, px(x), height - bottom))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%d</text>' % (px(x), height - bottom + 16, x))
    out.append('<text x="%d" y="%d" text-anchor="middle">subjects (8 meshes each), log scale</text>'
               % ((width + left - right) // 2, height - 12))
    for values, f, colour, label, target, unit, anchor, tx in (
            (total, ft, "#1f5fa8", "time (load + build)", TARGET_SECONDS, "s", "end", left - 6),
            (memory, fm, "#b5482a", "peak memory", TARGET_GIB, "GiB", "start", width - right + 6)):
        points = " ".join("%.1f,%.1f" % (px(x), py(f(v))) for x, v in zip(xs, values))
        out.append('<polyline points="%s" fill="none" stroke="%s" stroke-width="2"/>' % (points, colour))
        for x, v in zip(xs, values):
            out.append('<circle cx="%.1f" cy="%.1f" r="3.5" fill="%s"/>' % (px(x), py(f(v)), colour))
            out.append('<text x="%d" y="%.1f" text-anchor="%s" fill="%s">%.3g %s</text>'
                       % (tx, py(f(v)) + 4, anchor, colour, v, unit))
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="%s" stroke-dasharray="5,4"/>'
                   % (left, py(f(target)), width - right, py(f(target)), colour))
        out.append('<text x="%.1f" y="%.1f" text-anchor="%s" fill="%s">%s (target %g %s)</text>'
                   % (left + 8 if anchor == "end" else width - right - 8, py(f(target)) - 5,
                      "start" if anchor == "end" else "end", colour, label, target, unit))
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sizes", default=",".join(map(str, SIZES)), help="subjects per database, comma-separated")
    ap.add_argument("--database", help="an existing sample database of at least the largest size (bin/hyojo "
                                       "sample-db --subjects 400), instead of writing one")
    ap.add_argument("--write-docs", action="store_true", help="also write docs/benchmarks.md and the plot")
    ap.add_argument("--plot", help="also write the plot (SVG) to this file")
    ap.add_argument("--json", action="store_true", help="end with the measured rows as one JSON line")
    ap.add_argument("--measure", help=argparse.SUPPRESS)  # the child process: one database
    args = ap.parse_args()
    if args.measure:
        measure(args.measure)
        return
    sizes = sorted(int(s) for s in args.sizes.split(","))
    from hyojo.core.sample.sample_database import write_sample_database
    rows, loads = [], []
    with tempfile.TemporaryDirectory(prefix="hyojo-bench-scale-") as tmp:
        full = args.database
        if full is None:
            full = os.path.join(tmp, "db%d" % sizes[-1])
            t = time.perf_counter()
            sys.stderr.write("bench-scale: writing a %d-subject sample database to %s...\n" % (sizes[-1], tmp))
            write_sample_database(full, sizes[-1], 0)
            sys.stderr.write("bench-scale: written in %.0f s\n" % (time.perf_counter() - t))
        for n in sizes:
            # Each size its own folder beside the full one (whose own name is taken by the largest size).
            db = subset(full, os.path.join(tmp, "first%d" % n), n)
            loads.append(load_average())
            result = subprocess.run([sys.executable, os.path.abspath(__file__), "--measure", db],
                                    check=True, capture_output=True, text=True)
            rows.append(json.loads(result.stdout.strip().splitlines()[-1]))
            sys.stderr.write("bench-scale: %s\n" % json.dumps(rows[-1]))
    lines = ["| subjects | meshes | loading | model build | total (wall) | CPU time | peak memory | components K |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append("| %d | %d | %.1f s | %.1f s | %.1f s | %.1f s | %.2f GiB | %d |"
                     % (r["subjects"], r["meshes"], r["load_s"], r["build_s"], r["load_s"] + r["build_s"],
                        r["cpu_s"], r["peak_gib"], r["components"]))
    largest = rows[-1]
    lines += ["", "![Time and peak memory against subjects](%s)" % PLOT, "",
              "%d cores; load average %s while measuring (1-minute, before each size). The %d-subject database "
              "took %.1f s (target %g s; its CPU time, %.1f s, changes little with the machine's load: on %d "
              "idle cores at best %.1f s) and %.2f GiB (target %g GiB)."
              % (os.cpu_count(), ", ".join("%.1f" % x for x in loads), largest["subjects"],
                 largest["load_s"] + largest["build_s"], TARGET_SECONDS, largest["cpu_s"], os.cpu_count(),
                 largest["cpu_s"] / os.cpu_count(), largest["peak_gib"], TARGET_GIB)]
    print("\n".join(lines))
    if args.plot:
        from hyojo.core.atomic import write_text_atomically
        write_text_atomically(args.plot, plot_svg(rows))
    if args.json:
        print(json.dumps(rows))
    if args.write_docs:
        from hyojo.core.atomic import write_text_atomically
        write_text_atomically(os.path.join(REPO, "docs", PLOT), plot_svg(rows))
        write_docs_section("scale bench", lines)


if __name__ == "__main__":
    main()
