"""make bench-auto-landmarks: automatic landmarks on heads turned, scaled (0.01-100) and moved at
random, against the truth, and the expression keys they give against keys from the true landmarks;
people of the face pack (random identity weights) and, when ../shared exists, corpus heads
(ICT-FaceKit's 100 identity modes, beyond the pack's prior), in their own topology and remeshed
(decimated to ~5k vertices, subdivided to ~100k triangles)."""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

from bench_common import MAKE_FACE_DB, make_face_db, write_docs_section

from hyojo.core.face_pack import load_face_pack
from hyojo.core.fit.auto_landmarks import place_landmarks
from hyojo.core.fit.face_fit import bind_face
from hyojo.core.meshio import read_mesh
from hyojo.core.model.database import load_database
from hyojo.core.model.model import build_model
from hyojo.core.sample.heads import Head, pack_head, posed, remeshed
from hyojo.core.sample.sample_database import write_sample_database
from hyojo.core.scan.registration import read_landmarks
from hyojo.core.scan.units import MM_PER_UNIT

SEED = 20
KEY_EXPRESSION = "a"   # the widest mouth: where a landmark error would show most


def corpus_heads(count, folder):
    """Neutral heads of `count` corpus subjects (ICT-FaceKit's 100 modes) with their landmarks."""
    root = make_face_db(os.path.join(folder, "corpus"), count)
    heads = []
    for subject in sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d)))[:count]:
        mesh = read_mesh(os.path.join(root, subject, "neutral.obj"))
        names, points, _ = read_landmarks(os.path.join(root, subject, "neutral.landmarks.json"))
        heads.append((mesh, dict(zip(names, points.tolist()))))
    return heads


def landmark_error_mm(found, truth, scale, pack):
    """Median and max distance (mm of the person) over the landmarks both have."""
    to_mm = MM_PER_UNIT[pack.units] / scale
    d = np.array([np.linalg.norm(np.subtract(found[n], truth[n])) for n in truth if n in found]) * to_mm
    return float(np.median(d)), float(d.max())


def key_difference_mm(model, head, found, pack):
    """95th percentile and max (over the face's vertices that move) of |key from the found landmarks
    - key from the true ones|, in the model's mm."""
    args = (head.vertices, head.face_offsets, head.face_indices)
    auto = bind_face(model, *args, landmarks=found).displacement(model, KEY_EXPRESSION)
    true = bind_face(model, *args, landmarks=head.landmarks).displacement(model, KEY_EXPRESSION)
    to_mm = MM_PER_UNIT[pack.units] / 10.0 ** np.round(np.log10(head.scale))
    moving = np.linalg.norm(true, axis=1) * to_mm > 0.1
    d = np.linalg.norm(auto - true, axis=1)[moving] * to_mm
    return float(np.quantile(d, 0.95)), float(d.max())


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--heads", type=int, default=40, help="heads in all (half from the corpus when it exists)")
    parser.add_argument("--keyed", type=int, default=10, help="heads whose keys are compared too")
    parser.add_argument("--remeshed", type=int, default=4, help="heads also decimated and subdivided")
    parser.add_argument("--write-docs", action="store_true", help="write the figures into docs/addon.md")
    args = parser.parse_args()
    pack = load_face_pack()
    rng = np.random.default_rng(SEED)
    with tempfile.TemporaryDirectory() as folder:
        model = None
        from_corpus = args.heads // 2 if os.path.exists(MAKE_FACE_DB) else 0
        heads = [("pack", pack_head(pack, rng.normal(size=pack.identity_mode_count), rng))
                 for _ in range(args.heads - from_corpus)]
        for mesh, truth in corpus_heads(from_corpus, folder) if from_corpus else []:
            vertices, landmarks, scale = posed(mesh.vertices, truth, rng)
            heads.append(("corpus", Head(vertices, mesh.face_offsets, mesh.face_indices, landmarks, scale)))
        rows = []
        for k, (source, head) in enumerate(heads):
            variants = [("own", head)]
            if k < args.remeshed or (source == "corpus" and k - (args.heads - from_corpus) < args.remeshed):
                variants += [(kind, remeshed(head, kind)) for kind in ("decimated", "subdivided")]
            for mesh_kind, h in variants:
                t = time.perf_counter()
                fit = place_landmarks(h.vertices, h.face_offsets, h.face_indices, pack)
                seconds = time.perf_counter() - t
                median, worst = landmark_error_mm(fit.landmarks, h.landmarks, h.scale, pack)
                keyed = k < args.keyed or (source == "corpus" and k - (args.heads - from_corpus) < args.keyed // 2)
                if keyed and model is None:
                    print("bench: building a model from 12 sample people ...", flush=True)
                    model = build_model(load_database(write_sample_database(os.path.join(folder, "db"), 12,
                                                                            seed=SEED)), method="linear")
                keys = key_difference_mm(model, h, fit.landmarks, pack) if keyed else (np.nan, np.nan)
                rows.append((source, mesh_kind, len(h.vertices), median, worst, fit.bend_mm, fit.warning is not None,
                             keys[0], keys[1], seconds))
                print("%-6s %-10s %6d verts scale %8.4g: landmarks median %.2f max %.2f mm, bend %.1f mm%s, "
                      "keys p95 %s max %s mm, %.1f s" % (source, mesh_kind, len(h.vertices), h.scale, median, worst,
                                                         fit.bend_mm, " WARNING" if fit.warning else "",
                                                         "%.3f" % keys[0], "%.3f" % keys[1], seconds), flush=True)
    lines = summary(rows)
    print("\n".join(lines))
    print("load: %s" % os.getloadavg()[0])
    if args.write_docs:
        write_docs_section("auto-landmarks", lines, doc="addon.md")


def summary(rows):
    lines = ["| heads | mesh | vertices | landmark error, median of medians (mm) | worst landmark (mm) | "
             "keys vs true landmarks, p95 / max (mm) | warned | seconds (median) |", "|---|---|---|---|---|---|---|---|"]
    for source in ("pack", "corpus"):
        for mesh_kind in ("own", "decimated", "subdivided"):
            group = [r for r in rows if r[0] == source and r[1] == mesh_kind]
            if not group:
                continue
            g = np.array([r[2:] for r in group], float)
            keyed = g[~np.isnan(g[:, 5])]
            keys = ("%.2f / %.2f (%d keyed)" % (np.median(keyed[:, 5]), keyed[:, 6].max(), len(keyed))
                    if len(keyed) else "-")
            lines.append("| %d %s | %s | %d | %.2f | %.2f | %s | %d | %.1f |" % (
                len(group), source, mesh_kind, int(np.median(g[:, 0])), np.median(g[:, 1]), g[:, 2].max(), keys,
                int(g[:, 4].sum()), np.median(g[:, 7])))
    return lines


if __name__ == "__main__":
    sys.exit(main())
