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
from functools import lru_cache
from typing import List, Optional

import numpy as np

from ..easing import LINEAR_BELOW_A, ease_array, native_a
from ..errors import HyojoError
from ..expressions import LEARNT_EXPRESSIONS

CHANNELS = LEARNT_EXPRESSIONS
VOWEL_INDEX = {v: CHANNELS.index(v) for v in "aiueo"}
SMILE_INDEX = CHANNELS.index("smile_closed")
ROUNDED_U = 0.6
NASAL_SHARE = 0.35
SOKUON_SHARE = 0.7
LONG_HOLD = 0.7          # ー holds the vowel until this share of the mora
# ン before m/b/p is already said as [m]: the lips meet early in its beat and stay shut into the onset.
HATSUON_CLOSURE_AT = 0.3
MID_MORA = 0.5           # other ン and ッ targets, and a pause's, sit in the middle of their beat
SHORT_PAUSE_SECONDS = 0.15  # pauses shorter than this relax only half way
SHORT_PAUSE_SHARE = 0.5     # the share of the previous shape a short pause keeps
LEAD_SECONDS = 0.1          # planned speech starts this long after the utterance's first (neutral) frame
TAIL_SECONDS = 0.2          # and closes to neutral over this long after its last mora
PRIORITY = {"vowel": 3, "closure": 2, "rounded": 1, "hold": 1, "rest": 0}
# No key may move by more than this share of its 0-1 range from one frame to the next: a closure
# or a vowel onset then takes at least two frames (41.7 ms at 24 fps), and no single frame pops.
MAX_STEP = 0.6


@dataclass
class Target:
    time: float            # seconds from the utterance start
    weights: np.ndarray    # (7,)
    kind: str              # vowel | closure | rounded | hold | rest
    mora: int = -1         # index of the mora it belongs to (-1: the edges)
    frame: int = 0         # after snapping
    ease_a: Optional[float] = None   # the transition to the next target's own sigmoid (None: the track's)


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
                out.append(Target(tm.start + HATSUON_CLOSURE_AT * length, np.zeros(len(CHANNELS)), "closure", k))
            else:
                out.append(Target(tm.start + MID_MORA * length, NASAL_SHARE * previous, "hold", k))
        elif m.kind == "sokuon":
            if m.bilabial_closure:
                out.append(Target(tm.start + MID_MORA * length, np.zeros(len(CHANNELS)), "closure", k))
            else:
                out.append(Target(tm.start + MID_MORA * length, SOKUON_SHARE * previous, "hold", k))
        elif m.is_pause:
            share = 0.0 if length >= SHORT_PAUSE_SECONDS else SHORT_PAUSE_SHARE
            out.append(Target(tm.start + MID_MORA * length, share * previous, "rest", k))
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


@lru_cache(maxsize=65536)   # a script asks for the same few spans and coefficients per transition
def _largest_step(span, easing, a):
    """The largest share of a transition one frame covers when it spans `span` frames."""
    return float(np.diff(ease_array(np.arange(span + 1) / span, easing, a)).max())


def _change(targets, k):
    return float(np.abs(targets[k + 1].weights - targets[k].weights).max())


def _pops(targets, k, max_step):
    """Whether targets[k] -> targets[k + 1] would move a key by more than max_step in its one frame."""
    return targets[k + 1].frame - targets[k].frame == 1 and _change(targets, k) > max_step + 1e-9


def limit_steps(targets, easing="sigmoid", a=None, max_step=MAX_STEP):
    """Snapped targets with no key moving by more than `max_step` between two frames.

    A one-frame transition that changes a key by more: one of its targets moves a frame away (the
    earlier back first: the lips anticipate the next sound), or, with no room, the less important
    is dropped. A longer one whose sigmoid is too steep in its middle frame (3 frames at a = 10
    cover 0.69 in the middle one) gets a gentler sigmoid of its own (``ease_a``); 2 frames always
    cover half each. The first rest stays at frame 0, the closing rest may move on."""
    targets = list(targets)
    for _ in range(4 * len(targets)):
        bad = next((k for k in range(len(targets) - 1) if _pops(targets, k, max_step)), None)
        if bad is None:
            break
        if not _spread(targets, bad, max_step):
            drop = bad if PRIORITY[targets[bad].kind] < PRIORITY[targets[bad + 1].kind] else bad + 1
            if drop in (0, len(targets) - 1):   # the edges stay; the rest of the utterance moves on a frame
                for t in targets[bad + 1:]:
                    t.frame += 1
            else:
                del targets[drop]
    if easing == "sigmoid":
        for k in range(len(targets) - 1):
            targets[k].ease_a = _gentle_a(targets[k + 1].frame - targets[k].frame, _change(targets, k), a, max_step)
    return targets


def _spread(targets, k, max_step):
    """Moves targets[k] a frame back or targets[k + 1] a frame on, if its other neighbour leaves room
    (the transition on that side does not then pop)."""
    last = len(targets) - 1
    for moved, step in ((k, -1), (k + 1, 1)):
        other = moved + step   # the neighbour on the side it moves to
        if moved == 0:
            continue
        targets[moved].frame += step
        if other > last or (targets[other].frame != targets[moved].frame
                            and not _pops(targets, min(moved, other), max_step)):
            return True
        targets[moved].frame -= step
    return False


def _gentle_a(span, change, a, max_step, iterations=30):
    """The sigmoid coefficient for a `span`-frame transition changing a key by `change`: `a`, or the
    steepest gentler one whose largest frame step stays within max_step (None: `a` itself)."""
    if span < 3 or change * _largest_step(span, "sigmoid", a) <= max_step:
        return None
    a = float(native_a() if a is None else a)
    lo, hi = LINEAR_BELOW_A, a   # the linear end covers 1/span <= 1/3 a frame
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if change * _largest_step(span, "sigmoid", mid) <= max_step else (lo, mid)
    return lo


@dataclass
class MouthTrack:
    frames: np.ndarray       # (n,) frames from 0 (the utterance start)
    weights: np.ndarray      # (n, 7) key values per frame
    targets: List[Target]    # snapped targets (frame, weights, kind)


# A held expression ([expression NAME SECONDS] in a script) eases in and out over this long each way:
# about two morae at the default rate, slow enough to read as deliberate rather than spoken.
EXPRESSION_RAMP_SECONDS = 0.35


def expression_track(expression, hold_seconds, fps, ramp_seconds=EXPRESSION_RAMP_SECONDS, easing="sigmoid",
                     a=None) -> MouthTrack:
    """A held expression: neutral, eased in over ``ramp_seconds``, held, eased out."""
    if expression not in CHANNELS:
        raise HyojoError("unknown expression %r (use %s)" % (expression, ", ".join(CHANNELS)))
    w = np.zeros(len(CHANNELS))
    w[CHANNELS.index(expression)] = 1.0
    times = [0.0, ramp_seconds, ramp_seconds + hold_seconds, 2 * ramp_seconds + hold_seconds]
    targets = [Target(t, w if 0 < k < 3 else np.zeros(len(CHANNELS)), "vowel" if 0 < k < 3 else "rest")
               for k, t in enumerate(times)]
    targets = limit_steps(snap_targets(targets, fps), easing, a)
    return _sample(targets, easing, a)


def _sample(targets, easing, a):
    key_frames = np.array([t.frame for t in targets], float)
    key_weights = np.stack([t.weights for t in targets])
    frames = np.arange(int(key_frames[0]), int(key_frames[-1]) + 1)
    segment = np.clip(np.searchsorted(key_frames, frames, side="right") - 1, 0, len(targets) - 2)
    span = key_frames[segment + 1] - key_frames[segment]
    t = (frames - key_frames[segment]) / span
    p = ease_array(t, easing, a)
    for k in {k for k, target in enumerate(targets[:-1]) if target.ease_a is not None}:
        p[segment == k] = ease_array(t[segment == k], easing, targets[k].ease_a)   # a few gentler transitions
    p = p[:, None]
    return MouthTrack(frames, key_weights[segment] + p * (key_weights[segment + 1] - key_weights[segment]), targets)


def mouth_track(timeline, easing="sigmoid", a=None, smile: Optional[np.ndarray] = None) -> MouthTrack:
    """Per-frame key values for a timeline. ``smile``: a smile strength per frame (or a number)."""
    if not timeline.morae:
        raise HyojoError("nothing to say: the text has no morae")
    track = _sample(limit_steps(snap_targets(mouth_targets(timeline), timeline.fps), easing, a), easing, a)
    frames, weights, targets = track.frames, track.weights, track.targets
    if smile is not None:
        s = np.clip(np.broadcast_to(np.asarray(smile, float), frames.shape), 0.0, 1.0)[:, None]
        weights = (1.0 - s) * weights
        weights[:, SMILE_INDEX] += s[:, 0]
    return MouthTrack(frames, weights, targets)
