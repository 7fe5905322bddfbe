"""Blinks for a speaking face, so a clip does not stare: when they fall and how the lid moves.

People blink about 26 times a minute while talking (Bentivoglio et al. 1997, "Analysis of blink
rate patterns in normal subjects", Movement Disorders 12(6): 1028-1034: 17 a minute at rest, 26 in
conversation, 4.5 reading), one every 2.3 s on average with widely spread intervals, drawn here
from a gamma distribution (shape 2) of that mean, never closer than ``MIN_GAP_SECONDS``. A blink
closes faster than it opens (VanderWerf et al. 2003, "Eyelid movements: behavioral studies of
blinking in humans under different stimulus conditions", J Neurophysiology 89: 2784-2796): here
0.1 s down, 0.05 s shut, 0.2 s up, about 8 frames at 24 fps. Each transition takes at least two
frames, so no key moves more than the speech plan's step limit in one frame."""
import numpy as np

from .key_plan import ChannelKeys

BLINKS_PER_MINUTE = 26.0
INTERVAL_SHAPE = 2.0          # gamma shape: intervals spread like measured ones, few very short
MIN_GAP_SECONDS = 1.0
FIRST_AFTER_SECONDS = 0.4     # no blink on the very first frames of an utterance
CLOSE_SECONDS, SHUT_SECONDS, OPEN_SECONDS = 0.1, 0.05, 0.2
MIN_TRANSITION_FRAMES = 2
HANDLE_SHARE = 1.0 / 3.0      # smooth flat handles: the lid eases into and out of each pose


def blink_starts(seconds, seed, per_minute=BLINKS_PER_MINUTE):
    """Start times (seconds) of the blinks in an utterance `seconds` long; the same seed, the same blinks."""
    rng = np.random.default_rng(seed)
    mean = 60.0 / per_minute
    length = CLOSE_SECONDS + SHUT_SECONDS + OPEN_SECONDS
    starts, t = [], FIRST_AFTER_SECONDS + rng.uniform(0.0, mean)
    while t + length <= seconds:
        starts.append(float(t))
        t += max(MIN_GAP_SECONDS, rng.gamma(INTERVAL_SHAPE, mean / INTERVAL_SHAPE))
    return starts


def blink_key_frames(frame_count, fps, seed):
    """(frames, values) of the lid's keys over an utterance of `frame_count` frames from 0:
    open, shut, held shut, open again per blink. Empty when no blink fits."""
    close = max(MIN_TRANSITION_FRAMES, int(round(CLOSE_SECONDS * fps)))
    shut = max(1, int(round(SHUT_SECONDS * fps)))
    opening = max(MIN_TRANSITION_FRAMES, int(round(OPEN_SECONDS * fps)))
    frames, values = [], []
    for start in blink_starts((frame_count - 1) / fps, seed):
        f = int(round(start * fps))
        if frames and f <= frames[-1]:
            continue
        if f + close + shut + opening > frame_count - 1:
            break
        frames += [f, f + close, f + close + shut, f + close + shut + opening]
        values += [0.0, 1.0, 1.0, 0.0]
    return np.array(frames, float), np.array(values, float)


def blink_keys(frame_count, fps, seed):
    """The lid as ChannelKeys (flat Bezier handles), from frame 0 to frame_count - 1."""
    frames, values = blink_key_frames(frame_count, fps, seed)
    frames = np.concatenate([[0.0], frames, [frame_count - 1.0]])
    values = np.concatenate([[0.0], values, [0.0]])
    keep = np.concatenate([[True], np.diff(frames) > 0])   # a blink on the first or last frame shares it
    frames, values = frames[keep], values[keep]
    spans = np.diff(frames)
    left = np.concatenate([[HANDLE_SHARE * spans[0]], HANDLE_SHARE * spans])
    right = np.concatenate([HANDLE_SHARE * spans, [HANDLE_SHARE * spans[-1]]])
    return ChannelKeys(frames, values, left, right)


def blink_weights(frames, fps, seed):
    """The lid per frame (0 open, 1 shut) at `frames` (from 0), eased like the keys."""
    keys = blink_keys(int(frames[-1]) + 1, fps, seed)
    return np.interp(frames, keys.frames, keys.values)
