"""Editable speech keys: a mouth track as a few Bezier keys per channel instead of one per frame.

Each mouth target becomes a key on every channel that moves there, with flat handles whose length
makes the Bezier follow the track's sigmoid (``easing.sigmoid_bezier_handle``: at a = 10 within 0.05
of a transition). Keys in the middle of a run where a channel holds still are left out, since a
flat Bezier between two equal keys holds the value. A transition whose handles would move a key by
more than the plan's largest step in one frame gets shorter handles (a gentler ease)."""
from dataclasses import dataclass
from functools import lru_cache
from typing import List

import numpy as np

from ..easing import MAX_HANDLE_SHARE, flat_bezier_curve, sigmoid_bezier_handle
from .mouth_plan import MAX_STEP

# Handle shares tried, longest first, when a transition's handles are too steep for its frames.
_SHARE_STEPS = 26


@dataclass
class ChannelKeys:
    frames: np.ndarray         # (m,) frames from the utterance start
    values: np.ndarray         # (m,)
    left: np.ndarray           # (m,) handle length to the left, in frames (flat handles)
    right: np.ndarray          # (m,) handle length to the right, in frames


def bezier_steps(share, span):
    """The value, a share of the transition, at each whole frame of a `span`-frame flat Bezier."""
    x, y = flat_bezier_curve(share)
    return np.interp(np.arange(span + 1) / span, x, y)


# Remembered: a script's transitions repeat the same few (handle share, frames) pairs thousands of times.
@lru_cache(maxsize=65536)
def _largest_bezier_step(share, span):
    """The largest share of a transition one frame covers on a `span`-frame flat Bezier."""
    return float(np.diff(bezier_steps(share, span)).max())


def transition_shares(track, easing="sigmoid", a=None, max_step=MAX_STEP):
    """The handle share of each transition between the track's targets: the sigmoid's Bezier
    (each transition's own coefficient), shortened until no frame moves a key by more than max_step."""
    targets = track.targets
    shares = np.zeros(len(targets) - 1)
    if easing != "sigmoid":
        return shares   # linear keys
    cache = {}
    for k in range(len(targets) - 1):
        coefficient = targets[k].ease_a if targets[k].ease_a is not None else a
        if coefficient not in cache:
            cache[coefficient] = sigmoid_bezier_handle(coefficient)[0]
        span = targets[k + 1].frame - targets[k].frame
        change = float(np.abs(_values_at(track, k + 1) - _values_at(track, k)).max())
        for share in np.linspace(cache[coefficient], 0.0, _SHARE_STEPS):
            if change * _largest_bezier_step(float(share), int(span)) <= max_step + 1e-9:
                break
        shares[k] = share
    return shares


def _values_at(track, k):
    return track.weights[track.targets[k].frame - track.frames[0]]


def channel_keys(track, easing="sigmoid", a=None, max_step=MAX_STEP) -> List[ChannelKeys]:
    """One ChannelKeys per channel of `track` (a MouthTrack whose weights between targets follow
    its easing, smile layered as a constant)."""
    frames = np.array([t.frame for t in track.targets])
    values = track.weights[frames - track.frames[0]]
    spans = np.diff(frames).astype(float)
    handles = transition_shares(track, easing, a, max_step) * spans
    out = []
    for c in range(values.shape[1]):
        v = values[:, c]
        still = np.zeros(len(v), bool)
        still[1:-1] = (v[1:-1] == v[:-2]) & (v[1:-1] == v[2:])
        keep = np.flatnonzero(~still)
        left = np.zeros(len(keep))
        right = np.zeros(len(keep))
        # a kept key's handles: its own transitions' lengths (a held run's own length is then irrelevant)
        left[1:] = np.where(keep[1:] - keep[:-1] == 1, handles[keep[1:] - 1], MAX_HANDLE_SHARE * np.diff(frames[keep]))
        right[:-1] = np.where(keep[1:] - keep[:-1] == 1, handles[keep[:-1]], MAX_HANDLE_SHARE * np.diff(frames[keep]))
        left[0], right[-1] = right[0], left[-1]
        out.append(ChannelKeys(frames[keep].astype(float), v[keep], left, right))
    return out
