"""Hyojo's Python API inside Blender. The operators call these same functions.

    import hyojo.api as hy
    model = hy.load_model("/path/face.hyojo")
    names = hy.add_expression_shape_keys(bpy.context.object, model, strength=1.0, naming="vrm")
"""
import os

import numpy as np

from .blender import mesh_arrays, shape_keys
from .core.fit import face_fit
from .core.errors import HyojoError
from .core.model.model import Model, build_model_from_folder
from .core.naming import key_names

# Loaded models and face bindings are caches of files and of registration work (keyed by path and
# by object); the state itself lives in the .blend (paths, strengths, bindings as properties).
_models = {}
_bindings = {}
BINDING_PROPERTY = "hyojo_binding"


def load_model(path):
    """Load a .hyojo model (cached by path and modification time)."""
    path = os.path.abspath(bpy_path(path))
    stamp = os.path.getmtime(path) if os.path.exists(path) else None
    cached = _models.get(path)
    if cached is None or cached[0] != stamp:
        _models[path] = (stamp, Model.load(path))
    return _models[path][1]


def bpy_path(path):
    import bpy
    return bpy.path.abspath(path) if path.startswith("//") else path


def build_model(db_dir, progress=None, template=None, template_landmarks=None, skip_failed=False,
                on_scan=None, shape_prior=None, shape_prior_modes=None, blendshapes=None, shape_prior_weight=None,
                jobs=None, **options):
    """Build a model from a database folder (see hyojo.core.model.model.build_model for the options).
    A database of raw scans (manifest kind "scan", or when `template` is given) is registered onto
    the template first, with `shape_prior` (an .npz of identity modes, its first `shape_prior_modes`,
    held to their spread with `shape_prior_weight`) if given, and with the template's expression
    `blendshapes` (an .npz) fitted before each tracked scan, `jobs` subjects at a time (default one
    per core); `on_scan(subject, expression, error_or_None)` hears about every scan."""
    from .core.model.model import build_model as build_from_database
    from .core.progress import scaled
    root = bpy_path(db_dir)
    template, template_landmarks = _scan_template(root, template, template_landmarks)
    if template is None:
        if shape_prior or blendshapes:
            raise HyojoError("%s: a %s is for registering raw scans; this database needs no registration"
                             % (root, "shape prior" if shape_prior else "blendshape file"))
        model, _db = build_model_from_folder(root, progress=progress, **options)
        return model
    from .core.scan.registration import register_database
    db, reports, failures = register_database(root, template, template_landmarks,
                                              progress=scaled(progress, 0.0, 0.9), skip_failed=skip_failed,
                                              shape_prior=bpy_path(shape_prior) if shape_prior else None,
                                              shape_prior_modes=shape_prior_modes,
                                              shape_prior_weight=shape_prior_weight,
                                              blendshapes=bpy_path(blendshapes) if blendshapes else None,
                                              jobs=jobs)
    if on_scan:
        for key in reports:
            on_scan(key[0], key[1], None)
        for key, error in failures.items():
            on_scan(key[0], key[1], error)
    return build_from_database(db, progress=scaled(progress, 0.9, 1.0), **options)


def _scan_template(root, template, template_landmarks):
    """The template to register raw scans with: given, or named by a scan database's manifest."""
    import json
    if template:
        return bpy_path(template), bpy_path(template_landmarks) if template_landmarks else None
    manifest = os.path.join(root, "manifest.json")
    if os.path.exists(manifest):
        with open(manifest, encoding="utf-8") as f:
            data = json.load(f)
        if data.get("kind") == "scan" and data.get("template"):
            return (os.path.join(root, data["template"]["mesh"]), os.path.join(root, data["template"]["landmarks"]))
    return None, None


def landmarks_from_empties(obj):
    """Landmarks placed as empties parented to `obj`, in obj's coordinates. An empty's landmark is
    its 'hyojo_landmark' property, else its name 'hyojo_lm:NAME' (Blender may add '.001')."""
    points = {}
    inverse = obj.matrix_world.inverted()
    for child in obj.children:
        name = landmark_name(child)
        if name:
            points[name] = list(inverse @ child.matrix_world.translation)
    return points


def landmark_name(empty):
    if empty.type != "EMPTY":
        return None
    if "hyojo_landmark" in empty:
        return str(empty["hyojo_landmark"])
    if empty.name.startswith("hyojo_lm:"):
        return empty.name.split(":", 1)[1].split(".")[0]
    return None


def register_face(obj, model, landmarks=None, progress=None):
    """Bind `obj`'s mesh to the model: direct for the template topology, else registration from
    landmarks (a dict name -> xyz in the object's coordinates, or the empties parented to it)."""
    if obj is None or obj.type != "MESH":
        raise HyojoError("choose a mesh object as the target face")
    mesh = obj.data
    vertices = mesh_arrays.vertex_positions(mesh) if mesh.shape_keys is None else shape_keys.basis_positions(obj)
    if landmarks is None:
        landmarks = landmarks_from_empties(obj) or None
    offsets, indices = mesh_arrays.polygons(mesh) if landmarks else (None, None)
    binding = face_fit.bind_face(model, vertices, offsets, indices, landmarks, progress=progress)
    _store_binding(obj, binding)
    return binding


def _store_binding(obj, binding):
    data = {"kind": binding.kind, "frame": binding.frame.ravel().tolist(), "vertices": len(obj.data.vertices)}
    if binding.kind == "surface":
        data.update(bind_vertices=binding.vertices.ravel().tolist(), bind_weights=binding.weights.ravel().tolist(),
                    falloff=binding.falloff.tolist())
    obj.data[BINDING_PROPERTY] = data
    _bindings[obj.data.session_uid if hasattr(obj.data, "session_uid") else obj.data.name] = binding


def binding_of(obj):
    """The object's stored binding (from the cache, or rebuilt from the .blend's properties)."""
    uid = obj.data.session_uid if hasattr(obj.data, "session_uid") else obj.data.name
    cached = _bindings.get(uid)
    if cached is not None and (cached.kind == "template" or len(cached.falloff) == len(obj.data.vertices)):
        return cached
    data = obj.data.get(BINDING_PROPERTY)
    if data is None or data.get("vertices") != len(obj.data.vertices):
        return None
    frame = np.array(data["frame"], np.float32).reshape(3, 3)
    if data["kind"] == "template":
        binding = face_fit.FaceBinding("template", frame)
    else:
        binding = face_fit.FaceBinding("surface", frame,
                                       np.array(data["bind_vertices"], np.int32).reshape(-1, 3),
                                       np.array(data["bind_weights"], np.float32).reshape(-1, 3),
                                       np.array(data["falloff"], np.float32))
    _bindings[uid] = binding
    return binding


def add_expression_shape_keys(obj, model, strength=1.0, naming="hyojo", strengths=None, landmarks=None,
                              progress=None):
    """One shape key per expression on `obj` (its Basis is the neutral). Replaces only keys Hyojo
    made; returns the key names. `strengths` (expression -> q) overrides `strength` per expression."""
    names = key_names(naming)
    binding = register_face(obj, model, landmarks, progress=progress)
    strengths = strengths or {}
    displacements = {names[e]: binding.displacement(model, e, strengths.get(e, strength)) for e in model.expressions}
    try:
        return shape_keys.write_keys(obj, displacements)
    except ValueError as error:
        raise HyojoError(str(error)) from None


def update_expression_key(obj, model, expression, strength, naming="hyojo"):
    """Rewrites one expression's key for a new strength (the live slider)."""
    binding = binding_of(obj)
    name = key_names(naming)[expression]
    if binding is None or name not in shape_keys.hyojo_key_names(obj):
        return False
    shape_keys.set_key_offset(obj, name, binding.displacement(model, expression, strength))
    return True


# ---- speech -------------------------------------------------------------------------------------

def _speech_names(obj, naming):
    from .core.speech.mouth_plan import CHANNELS
    preset = naming or obj.hyojo.naming if hasattr(obj, "hyojo") else (naming or "hyojo")
    names = key_names(preset)
    ours = set(shape_keys.hyojo_key_names(obj))
    missing = [names[c] for c in CHANNELS if names[c] not in ours]
    if missing:
        raise HyojoError("%s has no Hyojo expression keys %s; generate the expression keys first (naming %r)"
                         % (obj.name, ", ".join(missing), preset))
    return [names[c] for c in CHANNELS]


def _scene_fps(scene):
    return scene.render.fps / scene.render.fps_base


def animate_timeline(obj, timeline, start_frame=1, label="speech", easing="sigmoid", a=None, smile=0.0,
                     naming=None, sound=None, bake=False):
    """Keys a Timeline (hyojo.core.speech.timing) on obj's expression keys from `start_frame`. With
    bake=True, writes one exact shape per frame instead (see bake_shapes)."""
    import bpy
    from .blender import speech_keys
    from .core.speech.mouth_plan import mouth_track
    names = _speech_names(obj, naming)
    track = mouth_track(timeline, easing=easing or "sigmoid", a=a, smile=smile or None)
    if bake:
        model = load_model(bpy.context.scene.hyojo.model_path)
        strip = speech_keys.key_baked(obj, track.frames, bake_shapes(obj, model, track), start_frame, label)
    else:
        strip = speech_keys.key_utterance(obj, track.frames, track.weights, names, start_frame, label)
    if sound:
        speech_keys.add_sound(bpy.context.scene, sound, start_frame)
    return {"label": label, "start_frame": int(start_frame), "end_frame": int(start_frame + track.frames[-1]),
            "morae": len(timeline.morae), "action": strip.action.name,
            "targets": [(int(start_frame + t.frame), t.kind) for t in track.targets],
            "mora_frames": _mora_frames(timeline, track, start_frame)}


def _mora_frames(timeline, track, start_frame):
    """One (frame, kana) per spoken mora: the frame of its most important mouth target."""
    from .core.speech.mouth_plan import PRIORITY
    best = {}
    for t in track.targets:
        if t.mora >= 0 and (t.mora not in best or PRIORITY[t.kind] > PRIORITY[best[t.mora].kind]):
            best[t.mora] = t
    return [(int(start_frame + best[k].frame), tm.mora.text) for k, tm in enumerate(timeline.morae)
            if tm.mora.kind != "pause" and k in best]


def bake_shapes(obj, model, track):
    """Per-frame offsets (n, N, 3) of a mouth track: at each frame the sum over expressions of the
    displacement at that expression's weight along its own transfer path (curved for RBF), so a
    ramp from neutral to one expression equals the model's generated sequence exactly."""
    from .core.speech.mouth_plan import CHANNELS
    from .editor.expressions.property_group import strengths
    binding = binding_of(obj)
    if binding is None:
        raise HyojoError("%s has no face binding; generate the expression keys first" % obj.name)
    q = strengths(obj)
    out = np.zeros((len(track.frames), len(obj.data.vertices), 3), np.float32)
    for i, w in enumerate(track.weights):
        d = np.zeros((model.vertex_count, 3), np.float32)
        for c, expression in enumerate(CHANNELS):
            if w[c] > 0:
                d += model.displacement_at(expression, q[expression], w[c])
        out[i] = binding.carry(d)
    return out


def animate_expression(obj, expression, hold_seconds=1.0, start_frame=1, easing=None, a=None, naming=None):
    """Show one expression (e.g. smile_open) for `hold_seconds`, eased in and out, as its own strip."""
    import bpy
    from .blender import speech_keys
    from .core.speech.mouth_plan import expression_track
    names = _speech_names(obj, naming)
    track = expression_track(expression, hold_seconds, _scene_fps(bpy.context.scene), easing=easing or "sigmoid", a=a)
    strip = speech_keys.key_utterance(obj, track.frames, track.weights, names, start_frame, expression)
    return {"label": expression, "start_frame": int(start_frame), "end_frame": int(start_frame + track.frames[-1]),
            "morae": 0, "action": strip.action.name,
            "targets": [(int(start_frame + t.frame), t.kind) for t in track.targets],
            "mora_frames": [(int(start_frame + track.targets[1].frame), expression)]}


def animate_text(obj, text, start_frame=1, rate=None, easing=None, a=None, smile=0.0, naming=None, sound=None,
                 bake=False):
    """Say `text` (kana, romaji or kanji) on obj's expression keys, starting at `start_frame`."""
    import bpy
    from .core.speech.morae import text_to_morae
    from .core.speech.mouth_plan import LEAD_SECONDS
    from .core.speech.timing import MORAE_PER_SECOND_DEFAULT, plan_timing
    timeline = plan_timing(text_to_morae(text), rate=rate or MORAE_PER_SECOND_DEFAULT,
                           fps=_scene_fps(bpy.context.scene), start=LEAD_SECONDS)
    return animate_timeline(obj, timeline, start_frame, text, easing, a, smile, naming, sound, bake)


def animate_voicevox(obj, query_path, wav=None, start_frame=1, easing=None, a=None, smile=0.0, naming=None):
    """Speech timed by a VOICEVOX audio_query JSON (and its WAV as a sound strip)."""
    import bpy
    from .core.speech.timing import read_voicevox_query, timing_from_voicevox
    timeline = timing_from_voicevox(read_voicevox_query(query_path), fps=_scene_fps(bpy.context.scene),
                                    name=query_path)
    return animate_timeline(obj, timeline, start_frame, os.path.basename(query_path), easing, a, smile, naming, wav)


def animate_lab(obj, lab_path, wav=None, start_frame=1, easing=None, a=None, smile=0.0, naming=None, units="auto"):
    """Speech timed by a .lab phoneme label file (Julius seconds or HTS 100 ns units)."""
    import bpy
    from .core.speech.timing import read_lab
    timeline = read_lab(lab_path, fps=_scene_fps(bpy.context.scene), units=units)
    return animate_timeline(obj, timeline, start_frame, os.path.basename(lab_path), easing, a, smile, naming, wav)


def animate_script(obj, path, start_frame=1, easing=None, a=None, naming=None):
    """Every utterance of a script (plain text or .srt) on the timeline; returns one result per line.
    A line that fails is reported with its line number and the rest go on."""
    import bpy
    from .core.speech.morae import text_to_morae
    from .core.speech.script import GAP_SECONDS, read_script
    from .core.speech.mouth_plan import LEAD_SECONDS, TAIL_SECONDS
    from .core.speech.timing import MORAE_PER_SECOND_DEFAULT, plan_timing
    fps = _scene_fps(bpy.context.scene)
    results, t = [], 0.0
    for u in read_script(bpy_path(path)):
        try:
            if u.expression:
                result = animate_expression(obj, u.expression, u.hold, start_frame + int(round((u.start if u.start
                                            is not None else t) * fps)), easing, a, naming)
                result["line"] = u.line
                results.append(result)
                t = (u.start if u.start is not None else t) + u.hold + 0.7 + GAP_SECONDS
                continue
            morae = text_to_morae(u.text)
            start = u.start if u.start is not None else t
            rate = u.rate or MORAE_PER_SECOND_DEFAULT
            spoken = sum(1 for m in morae if m.kind != "pause")
            if u.end is not None and spoken:  # SRT: fit the line into its interval
                room = u.end - start - LEAD_SECONDS - TAIL_SECONDS
                rate = max(rate, len(morae) / room) if room > 0 else rate
            timeline = plan_timing(morae, rate=rate, fps=fps, start=LEAD_SECONDS)
            result = animate_timeline(obj, timeline, start_frame + int(round(start * fps)), u.text, easing, a,
                                      u.smile, naming)
            result["line"] = u.line
            results.append(result)
            t = start + timeline.duration + TAIL_SECONDS + GAP_SECONDS
        except HyojoError as error:
            results.append({"line": u.line, "text": u.text, "error": str(error)})
    return results
