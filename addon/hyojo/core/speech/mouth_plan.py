"""Mouth shapes for speech: from timed morae to per-frame weights of the expression keys.

The plan follows the paper: vowel-to-vowel transitions chained through a word (each target is
reached exactly at its time, the next transition starts from it) with the sigmoid easing of
eq. 4, and lips closed by passing through the neutral mouth for m/b/p (its discussion section).

Targets, each a weight vector over the 7 expression keys (a i u e o smile_closed smile_open):
  * a vowel (a cv or vowel mora): that vowel at 1, due at the mora's ``vowel_start``;
  * bilabial closure (m/b/p onsets, ン before m/b/p, ッ before a bilabial): neutral (all 0, the
    closed mouth of the database's neutral face) at the consonant's start;
  * w and f onsets: rounded lips, ``ROUNDED_U`` of u, at the consonant's start;
  * ン elsewhere: the previous vowel relaxed to ``NASAL_SHARE`` (the jaw half closes, the tongue
    does the work); ッ elsewhere: the previous vowel held at ``SOKUON_SHARE`` (the lips keep their
    shape while the airflow stops); ー: the previous vowel held until late in the mora;
  * pauses relax to neutral (short word gaps only half way);
  * neutral before the first and after the last mora.

Coarticulation is windowed: every transition runs from one target to the next, so at fast speech
(3-frame morae) each target still gets its own frame at full weight and neighbouring morae share
the frames between them. Targets are snapped to whole frames; when two fall on one frame the
vowel wins. At every frame the weights are a blend of two targets whose weights sum to at most 1,
so they sum to at most 1 too. A smile curve s(t) is layered as (1 - s) * speech + s * smile_closed,
so the jaw is never opened twice.
"""
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from ..easing import ease_array
from ..errors import HyojoError
from ..expressions import LEARNT_EXPRESSIONS

CHANNELS = LEARNT_EXPRESSIONS
VOWEL_INDEX = {v: CHANNELS.index(v) for v in "aiueo"}
SMILE_INDEX = CHANNELS.index("smile_closed")
ROUNDED_U = 0.6
NASAL_SHARE = 0.35
SOKUON_SHARE = 0.7
LONG_HOLD = 0.7          # ー holds the vowel until this share of the mora
SHORT_PAUSE_SECONDS = 0.15  # pauses shorter than this relax only half way
LEAD_SECONDS = 0.1          # planned speech starts this long after the utterance's first (neutral) frame
TAIL_SECONDS = 0.2          # and closes to neutral over this long after its last mora
PRIORITY = {"vowel": 3, "closure": 2, "rounded": 1, "hold": 1, "rest": 0}


@dataclass
class Target:
    time: float            # seconds from the utterance start
    weights: np.ndarray    # (7,)
    kind: str              # vowel | closure | rounded | hold | rest
    mora: int = -1         # index of the mora it belongs to (-1: the edges)
    frame: int = 0         # after snapping


def _vowel(v, share=1.0):
    w = np.zeros(len(CHANNELS))
    if v in VOWEL_INDEX:
        w[VOWEL_INDEX[v]] = share
    return w


def mouth_targets(timeline) -> List[Target]:
    """The mouth targets of a timeline, in time order (before frame snapping)."""
    out = [Target(0.0, np.zeros(len(CHANNELS)), "rest")]
    previous = np.zeros(len(CHANNELS))
    for k, tm in enumerate(timeline.morae):
        m = tm.mora
        length = max(tm.end - tm.start, 1e-6)
        if m.kind in ("vowel", "cv"):
            if m.bilabial_closure:
                out.append(Target(tm.start, np.zeros(len(CHANNELS)), "closure", k))
            elif m.rounded and tm.vowel_start > tm.start:
                out.append(Target(tm.start, _vowel("u", ROUNDED_U), "rounded", k))
            previous = _vowel(m.vowel)
            out.append(Target(tm.vowel_start, previous, "vowel", k))
        elif m.kind == "long":
            out.append(Target(tm.start + LONG_HOLD * length, previous.copy(), "hold", k))
        elif m.kind == "hatsuon":
            if m.bilabial_closure:
                out.append(Target(tm.start + 0.3 * length, np.zeros(len(CHANNELS)), "closure", k))
            else:
                out.append(Target(tm.start + 0.5 * length, NASAL_SHARE * previous, "hold", k))
        elif m.kind == "sokuon":
            if m.bilabial_closure:
                out.append(Target(tm.start + 0.5 * length, np.zeros(len(CHANNELS)), "closure", k))
            else:
                out.append(Target(tm.start + 0.5 * length, SOKUON_SHARE * previous, "hold", k))
        elif m.kind == "pause":
            share = 0.0 if length >= SHORT_PAUSE_SECONDS else 0.5
            out.append(Target(tm.start + 0.5 * length, share * previous, "rest", k))
            previous = share * previous
        else:
            raise HyojoError("mora %d (%s) has an unknown kind %r" % (k, m.text, m.kind))
    end = max(timeline.duration, timeline.morae[-1].end if timeline.morae else 0.0) + TAIL_SECONDS
    out.append(Target(end, np.zeros(len(CHANNELS)), "rest"))
    return out


def snap_targets(targets, fps):
    """Targets on whole frames, strictly increasing; on a shared frame the more important wins."""
    kept: List[Target] = []
    for t in targets:
        t.frame = int(np.floor(t.time * fps + 0.5))
        if kept and t.frame <= kept[-1].frame:
            if t is targets[-1]:  # the closing neutral always gets its own frame
                t.frame = kept[-1].frame + 1
            elif PRIORITY[t.kind] > PRIORITY[kept[-1].kind] and len(kept) > 1:
                kept[-1] = t
                t.frame = max(t.frame, kept[-2].frame + 1)
                continue
            else:
                continue
        kept.append(t)
    return kept


@dataclass
class MouthTrack:
    frames: np.ndarray       # (n,) frames from 0 (the utterance start)
    weights: np.ndarray      # (n, 7) key values per frame
    targets: List[Target]    # snapped targets (frame, weights, kind)


def expression_track(expression, hold_seconds, fps, ramp_seconds=0.35, easing="sigmoid", a=None) -> MouthTrack:
    """A held expression: neutral, eased in over ``ramp_seconds``, held, eased out."""
    if expression not in CHANNELS:
        raise HyojoError("unknown expression %r (use %s)" % (expression, ", ".join(CHANNELS)))
    w = np.zeros(len(CHANNELS))
    w[CHANNELS.index(expression)] = 1.0
    times = [0.0, ramp_seconds, ramp_seconds + hold_seconds, 2 * ramp_seconds + hold_seconds]
    targets = [Target(t, w if 0 < k < 3 else np.zeros(len(CHANNELS)), "vowel" if 0 < k < 3 else "rest")
               for k, t in enumerate(times)]
    targets = snap_targets(targets, fps)
    return _sample(targets, easing, a)


def _sample(targets, easing, a):
    key_frames = np.array([t.frame for t in targets], float)
    key_weights = np.stack([t.weights for t in targets])
    frames = np.arange(int(key_frames[0]), int(key_frames[-1]) + 1)
    segment = np.clip(np.searchsorted(key_frames, frames, side="right") - 1, 0, len(targets) - 2)
    span = key_frames[segment + 1] - key_frames[segment]
    p = ease_array((frames - key_frames[segment]) / span, easing, a)[:, None]
    return MouthTrack(frames, key_weights[segment] + p * (key_weights[segment + 1] - key_weights[segment]), targets)


def mouth_track(timeline, easing="sigmoid", a=None, smile: Optional[np.ndarray] = None) -> MouthTrack:
    """Per-frame key values for a timeline. ``smile``: a smile strength per frame (or a number)."""
    if not timeline.morae:
        raise HyojoError("nothing to say: the text has no morae")
    track = _sample(snap_targets(mouth_targets(timeline), timeline.fps), easing, a)
    frames, weights, targets = track.frames, track.weights, track.targets
    if smile is not None:
        s = np.clip(np.broadcast_to(np.asarray(smile, float), frames.shape), 0.0, 1.0)[:, None]
        weights = (1.0 - s) * weights
        weights[:, SMILE_INDEX] += s[:, 0]
    return MouthTrack(frames, weights, targets)
