"""Speech on the timeline: one Action per utterance on the Hyojo shape keys, placed as an NLA strip,
and the voice as a sound strip. Replacing an utterance removes only Hyojo's own strips there."""
import json

import bpy
import numpy as np

from .compat import action_fcurves, key_action, sequencer_strips
from .speech_markers import remove_markers

UTTERANCE_TAG = "hyojo_utterance"
MORAE_TAG = "hyojo_morae"   # on an utterance's Action, JSON: [[frame from the strip's start, kana], ...]
TRACK_NAME = "Hyojo speech"
# A keyed weight this close to 1 is a target, not a transition (keys are float32).
FULL_WEIGHT = 0.999


def write_linear_keys(fcurves, key_name, frames, values):
    """One F-curve on shape key `key_name`'s value, linearly keyed at `frames` (no per-key Python)."""
    n = len(frames)
    linear = bpy.types.Keyframe.bl_rna.properties["interpolation"].enum_items["LINEAR"].value
    fcurve = fcurves.new('key_blocks["%s"].value' % key_name)
    fcurve.keyframe_points.add(n)
    co = np.empty(2 * n, np.float32)
    co[0::2] = frames
    co[1::2] = values
    fcurve.keyframe_points.foreach_set("co", co)
    fcurve.keyframe_points.foreach_set("interpolation", np.full(n, linear, np.int32))
    fcurve.update()
    return fcurve


def write_bezier_keys(fcurves, key_name, keys):
    """One F-curve on shape key `key_name`'s value from a core ChannelKeys: Bezier keys with flat,
    free handles of the planned lengths (Blender keeps free handles as written)."""
    n = len(keys.frames)
    fcurve = fcurves.new('key_blocks["%s"].value' % key_name)
    points = fcurve.keyframe_points
    points.add(n)
    # foreach_set ignores enum properties: the types are set per key (a few dozen keys, not vertices),
    # before the handles, so Blender does not recompute them
    for point in points:
        point.interpolation = "BEZIER"
        point.handle_left_type = point.handle_right_type = "FREE"
    for attribute, frames in (("co", keys.frames), ("handle_left", keys.frames - keys.left),
                              ("handle_right", keys.frames + keys.right)):
        co = np.empty(2 * n, np.float32)
        co[0::2] = frames
        co[1::2] = keys.values
        points.foreach_set(attribute, co)
    fcurve.update()
    return fcurve


def weights_action(name, frames, weights, key_names, channel_keys=None):
    """A Key Action on the keys `key_names`: the editable Bezier keys `channel_keys` (one core
    ChannelKeys per key), or else weights (n, channels) keyed linearly at every one of `frames`."""
    action = key_action(name)
    fcurves = action_fcurves(action)
    for c, key_name in enumerate(key_names):
        if channel_keys is not None:
            write_bezier_keys(fcurves, key_name, channel_keys[c])
        else:
            write_linear_keys(fcurves, key_name, frames, weights[:, c])
    return action


def utterance_strips(key):
    """(track, strip) of every NLA strip Hyojo keyed on the Key datablock `key` (None: no keys)."""
    ad = key.animation_data if key is not None else None
    if ad is None:
        return []
    return [(track, strip) for track in ad.nla_tracks for strip in track.strips
            if strip.action is not None and UTTERANCE_TAG in strip.action]


def utterance_range(key):
    """(first, last) frame of Hyojo's speech on `key`, or None when there is none."""
    strips = [strip for _track, strip in utterance_strips(key)]
    if not strips:
        return None
    return int(min(st.frame_start for st in strips)), int(max(st.frame_end for st in strips))


def peak_frames(key):
    """Scene frames where one of an utterance's channels is keyed at full weight: the mouth targets
    worth a picture each (a contact sheet's tiles)."""
    frames = []
    for _track, strip in utterance_strips(key):
        for fcurve in action_fcurves(strip.action):
            co = np.empty(2 * len(fcurve.keyframe_points), np.float32)
            fcurve.keyframe_points.foreach_get("co", co)
            frames.extend(int(strip.frame_start + f) for f in co[0::2][co[1::2] > FULL_WEIGHT])
    return sorted(set(frames))


def store_morae(strip, mora_frames):
    """Keeps the utterance's (scene frame, kana) mouth targets on its Action, for its captions."""
    # JSON: an ID property holds no list of strings
    strip.action[MORAE_TAG] = json.dumps([[int(frame - strip.frame_start), str(kana)] for frame, kana in mora_frames],
                                         ensure_ascii=False)


def spoken_utterances(key):
    """Each utterance on `key` as {label, start_frame, end_frame, mora_frames}, in time order."""
    spoken = []
    for _track, strip in utterance_strips(key):
        morae = [(int(strip.frame_start + f), str(kana)) for f, kana in json.loads(strip.action.get(MORAE_TAG, "[]"))]
        spoken.append({"label": str(strip.action[UTTERANCE_TAG]), "start_frame": int(strip.frame_start),
                       "end_frame": int(strip.frame_end), "mora_frames": morae})
    return sorted(spoken, key=lambda u: u["start_frame"])


def _strips_overlapping(track, first_frame, last_frame):
    """The strips of `track` that overlap [first_frame, last_frame]. Blender keeps a track's strips
    in time order without overlaps, so a binary search finds the first: keying a script's lines one
    after another then costs log(strips) per line, not every strip of the timeline."""
    strips = track.strips
    lo, hi = 0, len(strips)
    while lo < hi:
        mid = (lo + hi) // 2
        if strips[mid].frame_end < first_frame:
            lo = mid + 1
        else:
            hi = mid
    found = []
    while lo < len(strips) and strips[lo].frame_start <= last_frame:
        found.append(strips[lo])
        lo += 1
    return found


def remove_utterances(key, first_frame, last_frame):
    """Remove Hyojo's utterance strips (and their actions) that overlap [first_frame, last_frame]."""
    ad = key.animation_data if key is not None else None
    if ad is None:
        return 0
    removed = 0
    for track in ad.nla_tracks:
        for strip in _strips_overlapping(track, first_frame, last_frame):
            action = strip.action
            if action is None or UTTERANCE_TAG not in action:
                continue
            track.strips.remove(strip)
            remove_markers(action)
            if action.users == 0:
                bpy.data.actions.remove(action)
            removed += 1
    return removed


def key_utterance(obj, frames, weights, key_names, start_frame, label, channel_keys=None):
    """Keys `weights` (n, channels) at `frames` (from 0) on the keys `key_names` (or the editable
    `channel_keys`) as a new Action, placed as an NLA strip at `start_frame`. Returns the strip.
    The utterances it overlaps go first, so a re-animated one keeps its name."""
    key = obj.data.shape_keys
    remove_utterances(key, start_frame + frames[0], start_frame + frames[-1])
    action = weights_action("Hyojo: %s" % label, frames, weights, key_names, channel_keys)
    action[UTTERANCE_TAG] = label
    ad = key.animation_data or key.animation_data_create()
    for name in key_names:  # outside utterances the mouth rests at neutral
        key.key_blocks[name].value = 0.0
    tracks = [t for t in ad.nla_tracks if t.name.startswith(TRACK_NAME)]
    for track in tracks:
        try:
            strip = track.strips.new(action.name, int(start_frame), action)
            break
        except RuntimeError:  # overlaps a strip there (the artist's own): try the next track
            continue
    else:
        track = ad.nla_tracks.new()
        track.name = TRACK_NAME
        strip = track.strips.new(action.name, int(start_frame), action)
    strip.extrapolation = "NOTHING"
    strip.blend_type = "REPLACE"
    return strip


def remove_speech(key):
    """Removes every Hyojo utterance strip on `key` with its Action, and Hyojo's speech tracks
    left empty; returns how many strips went. For when the keys they drive are removed."""
    if key is None:
        return 0
    removed = remove_utterances(key, float("-inf"), float("inf"))
    if key.animation_data is not None:
        for track in [t for t in key.animation_data.nla_tracks if t.name.startswith(TRACK_NAME) and not t.strips]:
            key.animation_data.nla_tracks.remove(track)
    return removed


def next_start_frame(key, gap_frames, default):
    """The frame after the last Hyojo utterance on `key` plus `gap_frames`, or `default` when none."""
    spoken = utterance_range(key)
    return default if spoken is None else spoken[1] + 1 + int(gap_frames)


def key_baked(obj, frames, shapes, start_frame, label, extra_keys=()):
    """Baked speech: one shape key per frame (offsets `shapes` (n, N, 3) from the Basis), each at
    value 1 on its own frame only, in one Action placed as an NLA strip. Exact per-frame shapes,
    e.g. for the curved RBF transfer path, at the cost of a key per frame. `extra_keys`: (key name,
    core ChannelKeys) of other keys the utterance moves, e.g. the blink, keyed in the same Action."""
    from . import shape_keys
    key = obj.data.shape_keys
    basis = shape_keys.basis_positions(obj)
    remove_utterances(key, start_frame + frames[0], start_frame + frames[-1])
    prefix = "hyojo_bake:%s:" % label
    for block in [b for b in key.key_blocks if b.name.startswith(prefix)]:
        obj.shape_key_remove(block)
    action = key_action("Hyojo bake: %s" % label)
    action[UTTERANCE_TAG] = label
    fcurves = action_fcurves(action)
    for frame, shape in zip(frames, shapes):
        block = obj.shape_key_add(name="%s%04d" % (prefix, frame), from_mix=False)
        block.data.foreach_set("co", (basis + shape).ravel())
        block.value = 0.0
        write_linear_keys(fcurves, block.name, [frame - 1, frame, frame + 1], [0.0, 1.0, 0.0])
    for name, keys in extra_keys:
        write_bezier_keys(fcurves, name, keys)
        key.key_blocks[name].value = 0.0   # outside utterances it rests
    ad = key.animation_data or key.animation_data_create()
    track = next((t for t in ad.nla_tracks if t.name == TRACK_NAME + " (baked)"), None) or ad.nla_tracks.new()
    track.name = TRACK_NAME + " (baked)"
    strip = track.strips.new(action.name, int(start_frame), action)
    strip.extrapolation = "NOTHING"
    return strip


def add_sound(scene, path, start_frame, name="Hyojo voice"):
    """The voice as a sound strip starting at `start_frame` (replacing Hyojo's previous one there)."""
    editor = scene.sequence_editor or scene.sequence_editor_create()
    strips = sequencer_strips(editor)
    for old in list(strips):
        if old.get(UTTERANCE_TAG) and old.frame_start == start_frame:
            strips.remove(old)
    channel = 1 + max([s.channel for s in strips], default=0)
    strip = strips.new_sound(name, bpy.path.abspath(path), channel, int(start_frame))
    strip[UTTERANCE_TAG] = name
    return strip
