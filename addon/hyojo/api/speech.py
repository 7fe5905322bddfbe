"""Speech inside Blender: text, espeak-ng's voice, a recording, VOICEVOX, .lab and script timing keyed
on a face's expression keys as one NLA strip per utterance (or baked to one exact shape per frame)."""
import os

import numpy as np

from ..blender import shape_keys
from ..blender.paths import bpy_path
from ..core.errors import HyojoError
from ..core.naming import PRESETS, key_names
from ..core.speech.mouth_plan import EXPRESSION_RAMP_SECONDS
from .face import binding_of



def _speech_names(obj, naming):
    """The key names of the mouth channels under `naming`; None: the preset the keys were made with."""
    from ..core.speech.mouth_plan import CHANNELS
    ours = set(shape_keys.hyojo_key_names(obj))
    preset = naming or next((p for p, names in PRESETS.items() if all(names[c] in ours for c in CHANNELS)),
                            "hyojo")
    names = key_names(preset)
    missing = [names[c] for c in CHANNELS if names[c] not in ours]
    if missing:
        raise HyojoError("%s has no Hyojo expression keys %s; generate the expression keys first (naming %r)"
                         % (obj.name, ", ".join(missing), preset))
    return [names[c] for c in CHANNELS]


def _scene_fps():
    import bpy
    render = bpy.context.scene.render
    return render.fps / render.fps_base


def _result(label, start_frame, track, morae, action, mora_frames):
    return {"label": label, "start_frame": int(start_frame), "end_frame": int(start_frame + track.frames[-1]),
            "morae": morae, "action": action.name,
            "targets": [(int(start_frame + t.frame), t.kind) for t in track.targets],
            "mora_frames": mora_frames}


def _editable_keys(track, easing, a, per_frame, smile=0.0):
    """The track's editable Bezier keys per channel, or None for a key on every frame (asked for,
    or a smile that changes over time, which the target keys cannot carry)."""
    from ..core.speech.key_plan import channel_keys
    if per_frame or np.ndim(smile) > 0:
        return None
    return channel_keys(track, easing or "sigmoid", a)


def _blink_channel(obj, names, track, start_frame, blinks, naming):
    """(blink key's name, its per-frame weights, its editable keys) over the track's frames when
    `blinks` and obj has Hyojo's blink key, else None; each utterance blinks its own way (seeded by
    its start frame)."""
    from ..core.naming import blink_key_name
    from ..core.speech import blinks as lids
    from ..core.speech.mouth_plan import CHANNELS
    preset = naming or next((p for p, n in PRESETS.items() if [n[c] for c in CHANNELS] == names), "hyojo")
    name = blink_key_name(preset)
    if not blinks or name not in shape_keys.hyojo_key_names(obj):
        return None
    fps, seed = _scene_fps(), int(start_frame)
    return (name, lids.blink_weights(track.frames - track.frames[0], fps, seed),
            lids.blink_keys(len(track.frames), fps, seed))


def _with_blinks(obj, names, track, keys, start_frame, blinks, naming):
    """(key names, per-frame weights, editable keys) with the blink channel added (_blink_channel)."""
    blink = _blink_channel(obj, names, track, start_frame, blinks, naming)
    if blink is None:
        return names, track.weights, keys
    name, weights, lid_keys = blink
    return names + [name], np.column_stack([track.weights, weights]), None if keys is None else keys + [lid_keys]


def next_start_frame(obj):
    """The frame half a second (a script's gap) after the last Hyojo utterance on obj, or None when
    it has none: where the next utterance goes by default."""
    from ..blender import speech_keys
    from ..core.speech.script import GAP_SECONDS
    key = obj.data.shape_keys if obj is not None and obj.type == "MESH" else None
    if key is None or speech_keys.utterance_range(key) is None:
        return None
    return speech_keys.next_start_frame(key, round(GAP_SECONDS * _scene_fps()), None)


def animate_timeline(obj, timeline, start_frame=1, label="speech", easing="sigmoid", a=None, smile=0.0,
                     naming=None, sound=None, bake=False, model=None, strengths=None, per_frame=False,
                     blinks=True):
    """Keys a Timeline (hyojo.core.speech.timing) on obj's expression keys from `start_frame`: a
    Bezier key per mouth target on each channel that moves (an animator can edit them), or with
    per_frame=True a key on every frame. With bake=True, writes one exact shape per frame of
    `model` at `strengths` instead (see bake_shapes)."""
    import bpy
    from ..blender import speech_keys
    from ..core.speech.mouth_plan import mouth_track
    names = _speech_names(obj, naming)
    track = mouth_track(timeline, easing=easing or "sigmoid", a=a, smile=smile or None)
    if bake:
        if model is None:
            raise HyojoError("baked speech needs the model: pass model=hyojo.api.load_model(path)")
        blink = _blink_channel(obj, names, track, start_frame, blinks, naming)  # the lids keyed beside the shapes
        strip = speech_keys.key_baked(obj, track.frames, bake_shapes(obj, model, track, strengths), start_frame,
                                      label, extra_keys=[(blink[0], blink[2])] if blink else ())
    else:
        names, weights, keys = _with_blinks(obj, names, track, _editable_keys(track, easing, a, per_frame, smile),
                                            start_frame, blinks, naming)
        strip = speech_keys.key_utterance(obj, track.frames, weights, names, start_frame, label, keys)
    if sound:
        speech_keys.add_sound(bpy.context.scene, sound, start_frame)
    mora_frames = _mora_frames(timeline, track, start_frame)
    speech_keys.store_morae(strip, mora_frames)  # the captions read them back
    result = _result(label, start_frame, track, len(timeline.morae), strip.action, mora_frames)
    result["mora_starts"] = [(int(start_frame + tm.start_frame), tm.mora.text) for tm in timeline.morae
                             if not tm.mora.is_pause]
    return result


def add_mora_markers(scene, result):
    """Timeline markers for an utterance an animate_* function keyed (its `result`): one per spoken
    mora, named by its kana, at the mora's first frame. They go with the utterance: animating over
    it again or removing Hyojo's keys removes them, and no other marker. Returns how many were added."""
    import bpy
    from ..blender import speech_markers
    action = bpy.data.actions.get(result.get("action", ""))
    if action is None or not result.get("mora_starts"):
        return 0
    return speech_markers.add_markers(scene, action, result["mora_starts"])


def _mora_frames(timeline, track, start_frame):
    """One (frame, kana) per spoken mora: the frame of its most important mouth target."""
    from ..core.speech.mouth_plan import PRIORITY
    best = {}
    for t in track.targets:
        if t.mora >= 0 and (t.mora not in best or PRIORITY[t.kind] > PRIORITY[best[t.mora].kind]):
            best[t.mora] = t
    return [(int(start_frame + best[k].frame), tm.mora.text) for k, tm in enumerate(timeline.morae)
            if not tm.mora.is_pause and k in best]


def bake_shapes(obj, model, track, strengths=None):
    """Per-frame offsets (n, N, 3) of a mouth track: at each frame the sum over expressions of the
    displacement at that expression's weight along its own transfer path (curved for RBF), so a
    ramp from neutral to one expression equals the model's generated sequence exactly.
    `strengths` (expression -> q, default 1) are the strengths the keys were made with."""
    from ..core.speech.mouth_plan import CHANNELS
    fit = binding_of(obj)
    if fit is None:
        raise HyojoError("%s has no face binding; generate the expression keys first" % obj.name)
    q = {e: (strengths or {}).get(e, 1.0) for e in CHANNELS}
    out = np.zeros((len(track.frames), len(obj.data.vertices), 3), np.float32)
    for i, w in enumerate(track.weights):
        d = np.zeros((model.vertex_count, 3), np.float32)
        for c, expression in enumerate(CHANNELS):
            if w[c] > 0:
                d += model.displacement_at(expression, q[expression], w[c])
        out[i] = fit.carry(d)
    return out


def animate_expression(obj, expression, hold_seconds=1.0, start_frame=1, easing=None, a=None, naming=None,
                       per_frame=False, blinks=True):
    """Show one expression (e.g. smile_open) for `hold_seconds`, eased in and out, as its own strip."""
    from ..blender import speech_keys
    from ..core.speech.mouth_plan import expression_track
    names = _speech_names(obj, naming)
    track = expression_track(expression, hold_seconds, _scene_fps(), ramp_seconds=EXPRESSION_RAMP_SECONDS,
                             easing=easing or "sigmoid", a=a)
    names, weights, keys = _with_blinks(obj, names, track, _editable_keys(track, easing, a, per_frame), start_frame,
                                        blinks, naming)
    strip = speech_keys.key_utterance(obj, track.frames, weights, names, start_frame, expression, keys)
    return _result(expression, start_frame, track, 0, strip.action,
                   [(int(start_frame + track.targets[1].frame), expression)])


def animate_text(obj, text, start_frame=1, rate=None, easing=None, a=None, smile=0.0, naming=None, sound=None,
                 bake=False, model=None, strengths=None, spelling=False, per_frame=False, blinks=True):
    """Say `text` (kana, romaji or kanji) on obj's expression keys, starting at `start_frame`.
    Kanji are read as said unless `spelling`; the result's "warnings" name words read by a fallback."""
    from ..core.speech.morae import text_to_morae
    from ..core.speech.mouth_plan import LEAD_SECONDS
    from ..core.speech.timing import MORAE_PER_SECOND_DEFAULT, plan_timing
    warnings = []
    timeline = plan_timing(text_to_morae(text, spelling=spelling, warnings=warnings),
                           rate=rate or MORAE_PER_SECOND_DEFAULT, fps=_scene_fps(), start=LEAD_SECONDS)
    result = animate_timeline(obj, timeline, start_frame, text, easing, a, smile, naming, sound, bake, model,
                              strengths, per_frame, blinks)
    result["warnings"] = [str(w) for w in warnings]
    return result


def animate_espeak(obj, text, wav_path, start_frame=1, rate=None, pitch=None, voice=None, easing=None, a=None,
                   smile=0.0, naming=None, spelling=False, per_frame=False, blinks=True):
    """Say `text` with espeak-ng's Japanese voice: its WAV is written to `wav_path` (`//` is the
    .blend's folder) and added as a sound strip at `start_frame`, and the keys follow its timing.
    `rate` is in words a minute (default 175), `pitch` 0-100 (default 50), `voice` ja or a variant
    such as ja+f2."""
    from ..core.speech import voice as espeak
    warnings = []
    speech = espeak.speak_text(text, rate or espeak.DEFAULT_RATE, espeak.DEFAULT_PITCH if pitch is None else pitch,
                               voice or espeak.DEFAULT_VOICE, _scene_fps(), spelling=spelling, warnings=warnings)
    path = _voice_path(wav_path)
    espeak.write_wav(path, speech.samples, speech.sample_rate)
    result = animate_timeline(obj, speech.timeline, start_frame, text, easing, a, smile, naming, path,
                              per_frame=per_frame, blinks=blinks)
    result.update(warnings=[str(w) for w in warnings], wav=path)
    return result


def animate_recording(obj, wav_path, text, start_frame=1, easing=None, a=None, smile=0.0, naming=None,
                      spelling=False, min_confidence=None, per_frame=False, blinks=True):
    """Lip sync to the artist's own recording of `text`: each mora is found in the WAV (aligned to
    espeak-ng saying the same text), keyed there, and the WAV added as a sound strip at
    `start_frame`. A recording that does not match the text is refused (HyojoError), nothing keyed.
    The result's "alignment" holds the confidence and where the speech starts and ends."""
    from ..core.speech import recording
    from ..core.speech.morae import text_to_morae
    warnings = []
    morae = text_to_morae(text, spelling=spelling, warnings=warnings)
    path = bpy_path(wav_path)
    timeline, report = recording.align_wav(path, morae, _scene_fps(), recording.MIN_CONFIDENCE
                                           if min_confidence is None else min_confidence)
    result = animate_timeline(obj, timeline, start_frame, text, easing, a, smile, naming, path, per_frame=per_frame,
                              blinks=blinks)
    result.update(warnings=[str(w) for w in warnings], alignment=report)
    return result


def _voice_path(path):
    """An absolute path for a WAV Hyojo writes, its folder made."""
    path = bpy_path(path)
    os.makedirs(os.path.dirname(os.path.abspath(path)) or ".", exist_ok=True)
    return path


def animate_voicevox(obj, query_path, wav=None, start_frame=1, easing=None, a=None, smile=0.0, naming=None,
                     per_frame=False, blinks=True):
    """Speech timed by a VOICEVOX audio_query JSON (and its WAV as a sound strip)."""
    from ..core.speech.timing import read_voicevox_query, timing_from_voicevox
    timeline = timing_from_voicevox(read_voicevox_query(query_path), fps=_scene_fps(), name=query_path)
    return animate_timeline(obj, timeline, start_frame, os.path.basename(query_path), easing, a, smile, naming, wav,
                            per_frame=per_frame, blinks=blinks)


def animate_lab(obj, lab_path, wav=None, start_frame=1, easing=None, a=None, smile=0.0, naming=None, units="auto",
                per_frame=False, blinks=True):
    """Speech timed by a .lab phoneme label file (Julius seconds or HTS 100 ns units)."""
    from ..core.speech.timing import read_lab
    timeline = read_lab(lab_path, fps=_scene_fps(), units=units)
    return animate_timeline(obj, timeline, start_frame, os.path.basename(lab_path), easing, a, smile, naming, wav,
                            per_frame=per_frame, blinks=blinks)


def animate_script(obj, path, start_frame=1, easing=None, a=None, naming=None, spelling=False, voice_dir=None,
                   voice=None, per_frame=False, blinks=True):
    """Every utterance of a script (plain text or .srt) on the timeline; returns one result per line.
    A line that fails is reported with its line number and the rest go on. All lines are read in
    one batch (one MeCab start); words read by a fallback are in each result's "warnings".
    With `voice_dir`, espeak-ng says each line: VOICE_DIR/line_NNN.wav, a sound strip at its start,
    and the keys follow it; `voice` optionally sets espeak-ng's {"rate", "pitch", "voice"}."""
    from ..core.speech.kana import Options
    from ..core.speech.morae import texts_to_morae
    from ..core.speech.script import GAP_SECONDS, read_script
    fps = _scene_fps()
    utterances = read_script(bpy_path(path))
    spoken = [u for u in utterances if not u.expression]
    read = dict(zip(map(id, spoken), texts_to_morae([u.text for u in spoken], Options(spelling=spelling))))
    results, t = [], 0.0
    for u in utterances:
        start = u.start if u.start is not None else t
        try:
            if u.expression:
                result = animate_expression(obj, u.expression, u.hold, start_frame + int(round(start * fps)),
                                            easing, a, naming, per_frame, blinks)
                end = start + u.hold + 2 * EXPRESSION_RAMP_SECONDS
            else:
                morae, warnings = read[id(u)]
                result, end = _script_utterance(obj, u, morae, start, start_frame, fps, easing, a, naming,
                                                voice_dir and dict(voice or {}, folder=voice_dir), per_frame,
                                                blinks)
                result["warnings"] = [str(w) for w in warnings]
        except HyojoError as error:
            results.append({"line": u.line, "text": u.text, "error": str(error)})
            continue
        result["line"] = u.line
        results.append(result)
        t = end + GAP_SECONDS
    return results


def _script_utterance(obj, u, morae, start, start_frame, fps, easing, a, naming, voice=None, per_frame=False,
                      blinks=True):
    """One spoken script line (read into `morae`) from `start` seconds; returns (result, end in
    seconds). An SRT line is spoken faster when needed, so it fits into its subtitle's interval.
    With `voice` (espeak-ng options and the folder for its WAVs) espeak-ng says it."""
    from ..core.speech.mouth_plan import LEAD_SECONDS, TAIL_SECONDS
    from ..core.speech.timing import MORAE_PER_SECOND_DEFAULT, plan_timing
    if voice:
        from ..core.speech import voice as espeak
        speech = espeak.speak_morae(morae, voice.get("rate") or espeak.DEFAULT_RATE,
                                    voice.get("pitch", espeak.DEFAULT_PITCH), voice.get("voice") or espeak.DEFAULT_VOICE,
                                    fps)
        wav = _voice_path(os.path.join(voice["folder"], "line_%03d.wav" % u.line))
        espeak.write_wav(wav, speech.samples, speech.sample_rate)
        result = animate_timeline(obj, speech.timeline, start_frame + int(round(start * fps)), u.text, easing, a,
                                  u.smile, naming, wav, per_frame=per_frame, blinks=blinks)
        result["wav"] = wav
        return result, start + speech.timeline.duration + TAIL_SECONDS
    rate = u.rate or MORAE_PER_SECOND_DEFAULT
    if u.end is not None and any(not m.is_pause for m in morae):
        room = u.end - start - LEAD_SECONDS - TAIL_SECONDS
        rate = max(rate, len(morae) / room) if room > 0 else rate
    timeline = plan_timing(morae, rate=rate, fps=fps, start=LEAD_SECONDS)
    result = animate_timeline(obj, timeline, start_frame + int(round(start * fps)), u.text, easing, a, u.smile,
                              naming, per_frame=per_frame, blinks=blinks)
    return result, start + timeline.duration + TAIL_SECONDS
