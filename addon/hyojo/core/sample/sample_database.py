"""The built-in sample database: people drawn from the face pack, each with the paper's eight
expressions, written in the database layout Hyojo reads (manifest.json, sNNN/EXPR.obj|ply and
EXPR.landmarks.json; the layout of ICT-FaceKit's make_face_db.py, so tools read both).

* kind "mesh": registered meshes in the pack's skin topology (13,294 vertices, ICT's order), with
  skin colours; a model is built from them directly;
* kind "scan": what a front range scanner would have written (core/sample/range_scan.py): each
  file in a random pose, its own topology, depth noise, noisy landmarks, and SCAN.truth.npz with
  the truth (pose, the true vertices in the pack's topology, the weights used);
* template.obj and template.landmarks.json: the pack's generic skin (the registration template);
* new_faces/sNNN.obj: neutral people not in the database, for trying a model.
"""
import json
import os

import numpy as np

from ..atomic import replacing, write_text_atomically
from ..errors import HyojoError
from ..expressions import ALL_EXPRESSIONS
from ..face_pack import load_face_pack
from ..meshio import write_mesh
from .people import draw_person, skin_colours
from .range_scan import scan, triangles_of

UNITS_SCALE = {"cm": 1.0, "mm": 10.0}
POSE_MAX_DEGREES = 8.0
POSE_MAX_SHIFT_CM = 3.0
SCAN_NOISE_MM = 0.2
SCAN_LANDMARK_NOISE_MM = 1.0
MM_PER_CM = 10.0


def _random_pose(rng):
    axis = rng.standard_normal(3)
    axis /= np.linalg.norm(axis)
    angle = np.radians(rng.uniform(0.0, POSE_MAX_DEGREES))
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rotation = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
    shift = rng.standard_normal(3)
    shift *= POSE_MAX_SHIFT_CM * rng.random() ** (1 / 3) / np.linalg.norm(shift)
    return rotation, shift


def _write_landmarks(path, points, units):
    write_text_atomically(path, json.dumps({"units": units, "points": points}, indent=1))


def write_sample_database(out, subjects=8, seed=0, progress=None, extra_faces=0, kind="mesh", units="cm",
                          file_format="obj", pack=None):
    """Writes `subjects` people x 8 expressions (and `extra_faces` new neutral faces) to `out`."""
    if subjects < 1:
        raise HyojoError("a sample database needs at least 1 subject, got %d" % subjects)
    if kind not in ("mesh", "scan"):
        raise HyojoError("sample database kind must be mesh or scan, not %r" % kind)
    if units not in UNITS_SCALE:
        raise HyojoError("sample database units must be cm or mm, not %r" % units)
    if file_format not in ("obj", "ply"):
        raise HyojoError("sample database format must be obj or ply, not %r" % file_format)
    pack = pack or load_face_pack()
    scale = UNITS_SCALE[units]
    skin = pack.skin_vertex_count
    offsets, indices = pack.skin_faces()
    triangles = triangles_of(offsets, indices) if kind == "scan" else None
    os.makedirs(out, exist_ok=True)
    entries = []
    total = subjects * len(ALL_EXPRESSIONS) + extra_faces
    done = 0
    for k in range(subjects + extra_faces):
        person = draw_person(pack, seed, k)
        sid = "s%03d" % k
        is_new = k >= subjects
        folder = os.path.join(out, "new_faces" if is_new else sid)
        os.makedirs(folder, exist_ok=True)
        neutral = pack.face(person.identity)
        colours = skin_colours(pack, person, neutral)
        entry = {"id": sid, "files": {}, "landmarks": {}, "identity_weights": person.identity.round(5).tolist(),
                 "expression_weights": person.expressions}
        for expression in ("neutral",) if is_new else ALL_EXPRESSIONS:
            stem = os.path.join(folder, sid if is_new else expression)
            vertices = pack.face(person.identity, person.expressions[expression])
            landmarks = pack.landmarks(vertices)
            rng = np.random.default_rng([seed, k, ALL_EXPRESSIONS.index(expression), 1])
            if kind == "mesh" or is_new:
                path = stem + "." + file_format
                write_mesh(path, vertices[:skin] * scale, offsets, indices, colours)
                points = {n: (np.asarray(p) * scale).tolist() for n, p in landmarks.items()}
            else:
                path, points = _write_scan(stem, file_format, vertices[:skin], triangles, colours, landmarks, person,
                                           expression, scale, rng, pack)
            _write_landmarks(stem + ".landmarks.json", points, units)
            entry["files"][expression] = os.path.relpath(path, out)
            entry["landmarks"][expression] = os.path.relpath(stem + ".landmarks.json", out)
            done += 1
            if progress:
                progress(done / total, "%s %s" % (sid, expression))
        if not is_new:
            entries.append(entry)
        else:
            write_text_atomically(os.path.join(folder, sid + ".json"), json.dumps(entry, indent=1))
    generic = pack.vertices[:skin]
    write_mesh(os.path.join(out, "template.obj"), generic * scale, offsets, indices)
    _write_landmarks(os.path.join(out, "template.landmarks.json"),
                     {n: (np.asarray(p) * scale).tolist() for n, p in pack.landmarks(pack.vertices).items()}, units)
    manifest = {"format_version": 1, "kind": kind, "units": units, "expressions": list(ALL_EXPRESSIONS),
                "template": {"mesh": "template.obj", "landmarks": "template.landmarks.json"},
                "coordinate_frame": "x = subject's left, y = up, z = forward",
                "subjects": entries,
                "generator": {"name": "hyojo sample-db", "seed": seed, "face_pack": os.path.basename(pack.path),
                              "source": pack.source}}
    write_text_atomically(os.path.join(out, "manifest.json"), json.dumps(manifest, indent=1))
    return out


def _write_scan(stem, file_format, skin_vertices, triangles, colours, landmarks, person, expression, scale, rng, pack):
    """One simulated scan in a random pose, in file units, with noisy landmarks and its truth."""
    rotation, shift = _random_pose(rng)
    posed = skin_vertices.astype(np.float64) @ rotation.T + shift
    result = scan(posed, triangles, colours, rng, noise_cm=SCAN_NOISE_MM / MM_PER_CM)
    path = stem + "." + file_format
    offsets = np.arange(0, 3 * len(result.faces) + 1, 3, dtype=np.int32)
    write_mesh(path, result.vertices * scale, offsets, result.faces.ravel(), result.colours)
    true_points = {n: (np.asarray(p) @ rotation.T + shift) * scale for n, p in landmarks.items()}
    noise = SCAN_LANDMARK_NOISE_MM / MM_PER_CM * scale
    points = {n: (p + rng.normal(0.0, noise, 3)).tolist() for n, p in true_points.items()}
    names = np.array(pack.expression_names)
    weights = np.array([person.expressions[expression].get(n, 0.0) for n in pack.expression_names])
    with replacing(stem + ".truth.npz") as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, R=rotation, t=shift * scale, scale=np.float64(scale),
                     truth_vertices=(posed * scale).astype(np.float32),
                     landmarks_true=np.array([true_points[n] for n in pack.landmark_names]),
                     landmark_names=np.array(pack.landmark_names), identity_weights=person.identity,
                     expression_weights=weights, expression_names=names)
    return path, points
