"""hyojo.core.speech.blinks: blinks at a natural rate, seeded, never faster than the step limit."""
import numpy as np

from hyojo.core.speech.blinks import (BLINKS_PER_MINUTE, MIN_GAP_SECONDS, blink_key_frames, blink_keys,
                                      blink_starts, blink_weights)
from hyojo.core.speech.mouth_plan import MAX_STEP

FPS = 24


def test_the_rate_is_natural_and_the_gaps_are_never_short():
    counts = [len(blink_starts(600.0, seed)) / 10.0 for seed in range(20)]   # blinks a minute
    assert abs(np.mean(counts) - BLINKS_PER_MINUTE) < 0.25 * BLINKS_PER_MINUTE, np.mean(counts)
    assert min(np.diff(blink_starts(600.0, 3)).min() for _ in range(1)) >= MIN_GAP_SECONDS


def test_the_same_seed_blinks_the_same():
    assert blink_starts(30.0, 7) == blink_starts(30.0, 7)
    assert blink_starts(30.0, 7) != blink_starts(30.0, 8)


def test_a_blink_closes_in_two_frames_or_more_and_fits_in_the_utterance():
    for seed in range(10):
        frames, values = blink_key_frames(200, FPS, seed)
        assert len(frames) % 4 == 0 and np.all(np.diff(frames) >= 1) and frames[-1] <= 199
        assert np.all(np.diff(frames)[np.abs(np.diff(values)) > 0] >= 2)
        w = blink_weights(np.arange(200), FPS, seed)
        assert np.abs(np.diff(w)).max() <= MAX_STEP and (w.max() == 1.0) == (len(frames) > 0)


def test_a_short_utterance_has_no_blink_but_keeps_its_ends():
    keys = blink_keys(8, FPS, 0)
    assert list(keys.frames) == [0.0, 7.0] and not keys.values.any()
