"""hyojo.core.speech.key_plan and the plan's step limit: speech as a few Bezier keys an animator can
edit, that follow the sigmoid and never pop, on the paper's ten words and a five-line script."""
import numpy as np
import pytest

from hyojo.core.easing import ease_array, flat_bezier_curve, sigmoid_bezier_handle
from hyojo.core.model.word_observers import PAPER_WORDS
from hyojo.core.speech.key_plan import bezier_steps, channel_keys
from hyojo.core.speech.morae import text_to_morae
from hyojo.core.speech.mouth_plan import LEAD_SECONDS, MAX_STEP, Target, limit_steps, mouth_track, CHANNELS
from hyojo.core.speech.timing import plan_timing

FPS = 24
# Five everyday sentences: greetings, a question, numbers, long vowels, ン and ッ.
SCRIPT = ["おはようございます。", "今日はいい天気ですね。", "ワインを三本買いました。", "ちょっと待ってください。",
          "明日の会議は何時からですか。"]
RATES = [6.5, 8.0]   # the plan's default and fast conversation (3-frame morae)


def track_of(text, rate, spelling=False):
    return mouth_track(plan_timing(text_to_morae(text, spelling=spelling), rate=rate, fps=FPS, start=LEAD_SECONDS))


def bezier_values(keys, frames):
    """A ChannelKeys evaluated at whole frames as Blender evaluates flat-handled Bezier keys."""
    out = np.empty(len(frames))
    for n, f in enumerate(frames):
        k = int(np.clip(np.searchsorted(keys.frames, f, side="right") - 1, 0, len(keys.frames) - 2))
        f0, f1 = keys.frames[k], keys.frames[k + 1]
        span = f1 - f0
        share = keys.right[k] / span
        x, y = flat_bezier_curve(share)   # symmetric handles: the left one of k+1 is as long
        out[n] = keys.values[k] + (keys.values[k + 1] - keys.values[k]) * np.interp((f - f0) / span, x, y)
    return out


ALL = [(w, r, True) for w in PAPER_WORDS for r in RATES] + [(s, r, False) for s in SCRIPT for r in RATES]


@pytest.mark.parametrize("text, rate, spelling", ALL)
def test_no_key_moves_more_than_the_step_limit_in_a_frame(text, rate, spelling):
    track = track_of(text, rate, spelling)
    assert np.abs(np.diff(track.weights, axis=0)).max() <= MAX_STEP + 1e-9, "per-frame keys"
    for keys in channel_keys(track):
        values = bezier_values(keys, track.frames)
        assert np.abs(np.diff(values)).max() <= MAX_STEP + 1e-6, "Bezier keys"


@pytest.mark.parametrize("text, rate, spelling", ALL)
def test_editable_keys_are_few_and_follow_the_sigmoid(text, rate, spelling):
    track = track_of(text, rate, spelling)
    morae = len(text_to_morae(text, spelling=spelling))
    deviation = 0.0
    for c, keys in enumerate(channel_keys(track)):
        moves = np.ptp(track.weights[:, c]) > 0
        if moves:
            assert len(keys.frames) <= 3 * morae, (CHANNELS[c], len(keys.frames), morae)
        else:
            assert len(keys.frames) == 2   # a still channel: its two ends
        deviation = max(deviation, np.abs(bezier_values(keys, track.frames) - track.weights[:, c]).max())
    assert deviation <= sigmoid_bezier_handle()[1] + 1e-6, deviation


def test_a_closure_before_a_vowel_takes_two_frames():
    # ございます at 8 morae a second: the m closure of ま fell on the frame before its a
    track = track_of("ございます", 8.0)
    kinds = [(t.frame, t.kind) for t in track.targets]
    closure = next(f for f, kind in kinds if kind == "closure")
    vowel = next(f for f, kind in kinds if kind == "vowel" and f > closure)
    assert vowel - closure >= 2, kinds


def test_a_one_frame_pop_moves_a_target_and_a_steep_three_frame_one_eases_gently():
    z = np.zeros(len(CHANNELS))
    a, u = z.copy(), z.copy()
    a[0], u[2] = 1.0, 0.6
    targets = [Target(0, z, "rest", frame=0), Target(0, u, "rounded", frame=4), Target(0, a, "vowel", frame=5),
               Target(0, z, "rest", frame=8)]
    kept = limit_steps(targets)
    assert [t.frame for t in kept] == [0, 3, 5, 8]   # the rounded onset comes a frame early
    assert kept[2].ease_a is not None and kept[2].ease_a < 10   # 5 -> 8 is 3 frames at full change
    steps = np.diff(ease_array(np.arange(4) / 3, "sigmoid", kept[2].ease_a))
    assert steps.max() == pytest.approx(MAX_STEP, abs=1e-3)


def test_the_bezier_handle_measures_its_fit():
    share, deviation = sigmoid_bezier_handle(10.0)
    x, y = flat_bezier_curve(share)
    assert deviation == pytest.approx(np.abs(y - ease_array(x, "sigmoid", 10.0)).max())
    assert 0.0 < deviation < 0.06 and share == 0.5     # the paper's a = 10: steep, handles at their longest
    gentle_share, gentle = sigmoid_bezier_handle(3.0)
    assert gentle < 0.01 and gentle_share < share
    np.testing.assert_allclose(bezier_steps(0.0, 4), np.linspace(0, 1, 5), atol=1e-3)   # no handles: a line


@pytest.mark.parametrize("a", [0.5, 3.0, 10.0, 25.0])
def test_the_bezier_handle_is_the_nearest_of_every_candidate(a):
    """All candidates are scored at once: the one picked is still the nearest, and the shortest
    handle on a tie (a = 0.5 leaves several within float noise of a line)."""
    from hyojo.core.easing import MAX_HANDLE_SHARE
    share, deviation = sigmoid_bezier_handle(a)
    scores = []
    for candidate in np.linspace(0.0, MAX_HANDLE_SHARE, 101):
        x, y = flat_bezier_curve(candidate)
        scores.append(np.abs(y - ease_array(x, "sigmoid", a)).max())
    assert deviation == min(scores) and share == np.linspace(0.0, MAX_HANDLE_SHARE, 101)[int(np.argmin(scores))]
    assert sigmoid_bezier_handle(a) is sigmoid_bezier_handle(a)   # remembered, not searched again
