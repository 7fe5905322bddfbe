"""Timeline markers, one per spoken mora of an utterance, named by its kana at the mora's first
frame: Hyojo remembers the markers it made on the utterance's Action and removes exactly those with
it (re-animating, Remove Hyojo Keys); the user's own markers are never touched."""
import json

import bpy

MARKERS_TAG = "hyojo_markers"  # Action property: {"scene": name, "markers": [[frame, name], ...]}


def add_markers(scene, action, mora_starts):
    """A marker per (frame, kana) of `mora_starts` on `scene`'s timeline, remembered on `action`;
    where a marker of that name already sits on that frame (the user's), none is added. Returns how many."""
    existing = {(m.frame, m.name) for m in scene.timeline_markers}
    made = []
    for frame, kana in mora_starts:
        if (int(frame), kana) in existing:
            continue
        scene.timeline_markers.new(kana, frame=int(frame))
        existing.add((int(frame), kana))
        made.append([int(frame), kana])
    action[MARKERS_TAG] = json.dumps({"scene": scene.name, "markers": made}, ensure_ascii=False)
    return len(made)


def remove_markers(action):
    """Removes the markers `action`'s utterance made (those still at their frame with their name)."""
    record = action.get(MARKERS_TAG)
    if not record:
        return 0
    record = json.loads(record)
    del action[MARKERS_TAG]
    scene = bpy.data.scenes.get(record["scene"])
    if scene is None:
        return 0
    ours = {(frame, name) for frame, name in record["markers"]}
    doomed = [m for m in scene.timeline_markers if (m.frame, m.name) in ours]
    for marker in doomed:
        scene.timeline_markers.remove(marker)
    return len(doomed)
