"""Live strength slider and key writes vs Blender's raw foreach_set, on a ~26.5k-vertex face and a
template-topology one (run inside Blender).

blender -b --factory-startup --python bench/bench_blender.py -- [--write-docs]
Prints time per slider update (RBF and linear models), the share of it spent outside foreach_set,
the ratio to a bare foreach_set of the same array, the key writes against as many foreach_set
calls, and the eyes' and teeth's key refresh on its own.
"""
import os
import sys
import tempfile
import time

import bmesh
import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import best_of, make_face_db, write_docs_section  # noqa: E402
import hyojo  # noqa: E402
import hyojo.api as api  # noqa: E402
from hyojo.blender import face_parts, mesh_arrays, shape_keys  # noqa: E402
from hyojo.core.fit import face_fit  # noqa: E402
from hyojo.core.model.database import load_database, read_landmarks_json  # noqa: E402
from hyojo.core.model.model import build_model  # noqa: E402


# Slider moves timed per row: the best of many, as a loaded machine leaves few undisturbed ones.
SLIDER_MOVES = 200


def slider_moves(obj, prop):
    """A slider move on `obj` alternating between two strengths, as a drag does."""
    state = {"q": 1.0}

    def move():
        state["q"] = 2.0 if state["q"] == 1.0 else 1.0
        setattr(obj.hyojo, prop, state["q"])
    return move


def paired_best(function, reference, repeats):
    """Best times of `function` and `reference` called in turn, so both see the same machine load."""
    ours, theirs = [], []
    for _ in range(repeats):
        ours.append(best_of(function, 1))
        theirs.append(best_of(reference, 1))
    return min(ours), min(theirs)


def load_average():
    with open("/proc/loadavg") as fh:
        return "load average %s on %d cores" % (fh.read().split()[0], os.cpu_count())


def main():
    with tempfile.TemporaryDirectory() as tmp:
        make_face_db(tmp, 12)
        db = load_database(tmp)
        landmarks, _ = read_landmarks_json(os.path.join(tmp, "s011", "neutral.landmarks.json"))
    model_path = os.path.join(tempfile.mkdtemp(), "m.hyojo")
    build_model(db.without(["s011"])).save(model_path)
    linear_path = os.path.join(os.path.dirname(model_path), "linear.hyojo")
    build_model(db.without(["s011"]), method="linear").save(linear_path)
    hyojo.register()
    bpy.context.scene.hyojo.model_path = model_path
    model = api.load_model(model_path)

    data = mesh_arrays.new_mesh("face", db.expression_mesh("s011", "neutral"), db.topology.face_offsets,
                                db.topology.face_indices)
    bm = bmesh.new()
    bm.from_mesh(data)
    bmesh.ops.subdivide_edges(bm, edges=[e for e in bm.edges if e.verts[0].index < 9409][: len(bm.edges) // 2], cuts=1)
    bm.to_mesh(data)
    bm.free()
    obj = bpy.data.objects.new("face", data)
    bpy.context.scene.collection.objects.link(obj)
    t = time.perf_counter()
    api.add_expression_shape_keys(obj, model, landmarks=landmarks)
    register_seconds = time.perf_counter() - t
    n = len(obj.data.vertices)
    fit_seconds, fit_keys = fit_against_full_schedule(obj, model, landmarks)

    block = obj.data.shape_keys.key_blocks["a"]
    coords = shape_keys.basis_positions(obj).ravel().copy()
    update, raw = paired_best(slider_moves(obj, "strength_a"), lambda: block.data.foreach_set("co", coords),
                              SLIDER_MOVES)
    basis_read, native_pass = slider_pieces(obj, model)
    # The path of models with more modes than FACE_SPACE_MODES, on the same face and model.
    from hyojo.api import face as face_api
    kept_modes, face_api.FACE_SPACE_MODES = face_api.FACE_SPACE_MODES, -1
    update_carried, raw_carried = paired_best(slider_moves(obj, "strength_a"),
                                              lambda: block.data.foreach_set("co", coords), SLIDER_MOVES)
    face_api.FACE_SPACE_MODES = kept_modes
    # The same face and fit with a linear model (its path is a straight line in PCA space).
    bpy.context.scene.hyojo.model_path = linear_path
    api.write_expression_keys(obj, api.load_model(linear_path))
    update_linear, raw_linear = paired_best(slider_moves(obj, "strength_a"),
                                            lambda: block.data.foreach_set("co", coords), SLIDER_MOVES)
    bpy.context.scene.hyojo.model_path = model_path

    # Writing the 7 expression keys and the blink on a template-topology face (through its fit) vs
    # as many raw foreach_set calls; and adding them, the template's similarity fit included.
    template_face = bpy.data.objects.new("template_face", mesh_arrays.new_mesh(
        "template_face", db.expression_mesh("s011", "neutral"), db.topology.face_offsets, db.topology.face_indices))
    bpy.context.scene.collection.objects.link(template_face)
    api.add_expression_shape_keys(template_face, model)
    blocks = [b for b in template_face.data.shape_keys.key_blocks][1:]
    flat = shape_keys.basis_positions(template_face).ravel().copy()
    write_keys, raw_keys = paired_best(lambda: api.write_expression_keys(template_face, model),
                                       lambda: [b.data.foreach_set("co", flat) for b in blocks], 30)
    add_keys = best_of(lambda: api.add_expression_shape_keys(template_face, model), 10)

    # The eyes and teeth: the parts' keys follow the face's on every slider move. The face's own
    # update is timed before they are added (a difference of two best-ofs can come out negative).
    update_template = best_of(slider_moves(template_face, "strength_a"), 10)
    face_parts.add_face_parts(template_face)
    refresh_parts = best_of(lambda: face_parts.refresh_part_keys(template_face, ["a"]), 10)
    parts_vertices = len(face_parts.parts_of(template_face).data.vertices)

    # Keying 1,000 morae: 100 utterances of 10 morae each, planned timing, one Action per utterance.
    bpy.context.scene.render.fps = 24
    t = time.perf_counter()
    for k in range(100):
        api.animate_text(obj, "あいうえおかきくけこ", start_frame=1 + 60 * k)
    keying = time.perf_counter() - t

    lines = [
        "| Hyojo in Blender %s | time | reference | time | ratio |" % bpy.app.version_string,
        "|---|---:|---|---:|---:|",
        "| live strength-slider update, %d-vertex registered face, RBF model, K=%d, %s (%.0f%% of it outside "
        "foreach_set; of that, reading the Basis %.3f ms, the native pass %.3f ms) | %.2f ms | raw `foreach_set` "
        "of the same array | %.2f ms | %.2fx |"
        % (n, model.components, key_path(model), 100 * (1 - raw / update), 1e3 * basis_read, 1e3 * native_pass,
           1e3 * update, 1e3 * raw, update / raw),
        "| the same, the displacement carried every move (the path of models with more than %d modes) | %.2f ms "
        "| raw `foreach_set` of the same array | %.2f ms | %.2fx |"
        % (face_api.FACE_SPACE_MODES, 1e3 * update_carried, 1e3 * raw_carried, update_carried / raw_carried),
        "| the same with a linear model | %.2f ms | raw `foreach_set` of the same array | %.2f ms | %.2fx |"
        % (1e3 * update_linear, 1e3 * raw_linear, update_linear / raw_linear),
        "| writing the 7 expression keys and the blink, %d-vertex template-topology face | %.2f ms "
        "| %d raw `foreach_set` | %.2f ms | %.2fx |"
        % (len(template_face.data.vertices), 1e3 * write_keys, len(blocks), 1e3 * raw_keys, write_keys / raw_keys),
        "| adding them (the template's similarity fit, then the write) | %.2f ms | %d raw `foreach_set` | %.2f ms "
        "| %.2fx |" % (1e3 * add_keys, len(blocks), 1e3 * raw_keys, add_keys / raw_keys),
        "| refreshing the eyes' and teeth's key after a slider move (%d part vertices), per key | %.2f ms "
        "| the face's slider update without it | %.2f ms | %.2fx |"
        % (parts_vertices, 1e3 * refresh_parts, 1e3 * update_template, refresh_parts / update_template),
        "| keying 1,000 morae (100 utterances, one Action and NLA strip each) | %.2f s | - | - | %.3f s per 100 morae |"
        % (keying, keying / 10),
        "",
        "Fitting the template to that mesh from landmarks and writing the 7 keys: %.2f s (load while measuring: "
        "%s). The fit alone (registration and binding) with the artist's short ICP schedule: %.2f s, %.2fx "
        "the same fit with a scan registration's full schedule (%.2f s); the keys of *a* differ from the full "
        "schedule's by %.3f mm on average, %.2f mm at the 99th percentile."
        % ((register_seconds, load_average(), fit_seconds[0], fit_seconds[0] / fit_seconds[1], fit_seconds[1])
           + fit_keys),
    ]
    print("\n".join(lines))
    if "--write-docs" in sys.argv:
        write_docs_section("blender bench", lines)


def key_path(model):
    from hyojo.api import face as face_api
    return ("the model's rows kept in the face's space" if model.components <= face_api.FACE_SPACE_MODES
            else "the displacement carried every move")


def slider_pieces(obj, model):
    """Best seconds of a slider move's two own pieces: reading the Basis, and the native pass that
    writes the key's coordinates into the arrays the slider keeps."""
    from hyojo.api import face as face_api
    fit = face_api.binding_of(obj)
    basis = shape_keys.basis_positions(obj, writable=False)
    out, scratch = face_api._slider_arrays(obj, model, basis)
    return (best_of(lambda: shape_keys.basis_positions(obj, writable=False), 200),
            best_of(lambda: face_api._key_positions(model, fit, "a", 1.5, basis, out, scratch), 200))


def fit_against_full_schedule(obj, model, landmarks):
    """Seconds of the face fit with FIT_SCHEDULE and with registration's full schedule (in that
    order), and the mean and 99th percentile of their keys' difference (mm)."""
    from hyojo.core.scan.units import MM_PER_UNIT
    vertices = shape_keys.basis_positions(obj)
    offsets, indices = mesh_arrays.polygons(obj.data)
    seconds, fits = [], []
    for schedule in (None, {}):
        t = time.perf_counter()
        fits.append(face_fit.bind_face(model, vertices, offsets, indices, landmarks, schedule=schedule))
        seconds.append(time.perf_counter() - t)
    quick, full = (fit.displacement(model, "a") for fit in fits)
    difference = np.linalg.norm(quick - full, axis=1) * MM_PER_UNIT["cm"]
    return seconds, (float(difference.mean()), float(np.percentile(difference, 99)))


main()
