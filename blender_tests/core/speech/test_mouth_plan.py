"""hyojo.core.speech.mouth_plan: mouth targets from timed morae, frame snapping, and the per-frame key
weights of speech (mouth_track) and of a held expression (expression_track), without Blender."""
import numpy as np
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech.morae import make_mora, text_to_morae
from hyojo.core.speech.mouth_plan import (CHANNELS, LEAD_SECONDS, LONG_HOLD, NASAL_SHARE, ROUNDED_U, SOKUON_SHARE,
                                          TAIL_SECONDS, Target, expression_track, mouth_targets, mouth_track,
                                          snap_targets)
from hyojo.core.speech.timing import Timeline, TimedMora, plan_timing

FPS = 24


def timeline(text, rate=6.5):
    return plan_timing(text_to_morae(text), rate=rate, fps=FPS, start=LEAD_SECONDS)


def weights(**channels):
    w = np.zeros(len(CHANNELS))
    for name, value in channels.items():
        w[CHANNELS.index(name)] = value
    return w


def frame_of(track, target):
    return int(np.nonzero(track.frames == target.frame)[0][0])


# ---- targets ------------------------------------------------------------------------------------

def test_vowels_are_due_at_their_vowel_start_and_m_closes_at_its_consonant():
    plan = timeline("アメリカ")
    targets = mouth_targets(plan)
    assert [t.kind for t in targets] == ["rest", "vowel", "closure", "vowel", "vowel", "vowel", "rest"]
    vowels = [t for t in targets if t.kind == "vowel"]
    assert [CHANNELS[int(np.argmax(t.weights))] for t in vowels] == ["a", "e", "i", "a"]
    assert all(t.weights.sum() == 1.0 for t in vowels)
    assert [t.time for t in vowels] == [plan.morae[t.mora].vowel_start for t in vowels]
    closure = targets[2]
    assert closure.mora == 1 and closure.time == plan.morae[1].start and not closure.weights.any()
    # neutral before the first mora and TAIL_SECONDS after the last
    assert targets[0].time == 0.0 and targets[-1].time == pytest.approx(plan.morae[-1].end + TAIL_SECONDS)
    assert not targets[0].weights.any() and not targets[-1].weights.any()


@pytest.mark.parametrize("text, kinds", [
    ("さんぽ", ["vowel", "closure", "closure", "vowel"]),    # ン before p closes, and so does p itself
    ("いっぱい", ["vowel", "closure", "closure", "vowel", "vowel"]),
    ("ウミガメ", ["vowel", "closure", "vowel", "vowel", "closure", "vowel"]),
])
def test_bilabial_closures(text, kinds):
    assert [t.kind for t in mouth_targets(timeline(text))[1:-1]] == kinds


def test_holds_relax_or_keep_the_previous_vowel():
    nasal = mouth_targets(timeline("かんじ"))[2]     # ン not before a bilabial: the jaw half closes
    assert nasal.kind == "hold" and np.allclose(nasal.weights, weights(a=NASAL_SHARE))
    sokuon = mouth_targets(timeline("きって"))[2]    # ッ not before a bilabial: the lips keep their shape
    assert sokuon.kind == "hold" and np.allclose(sokuon.weights, weights(i=SOKUON_SHARE))
    plan = timeline("アー")
    long_mark = mouth_targets(plan)[2]               # ー: the vowel held until late in its mora
    mora = plan.morae[1]
    assert long_mark.kind == "hold" and np.allclose(long_mark.weights, weights(a=1.0))
    assert long_mark.time == pytest.approx(mora.start + LONG_HOLD * (mora.end - mora.start))


def test_w_and_f_onsets_round_the_lips_before_the_vowel():
    plan = timeline("わふ")
    targets = mouth_targets(plan)
    assert [t.kind for t in targets[1:-1]] == ["rounded", "vowel", "rounded", "vowel"]
    assert np.allclose(targets[1].weights, weights(u=ROUNDED_U)) and targets[1].time == plan.morae[0].start


def test_long_pauses_relax_to_neutral_and_word_gaps_half_way():
    targets = mouth_targets(timeline("アメ。アメ アメ"))
    rests = [t for t in targets[1:-1] if t.kind == "rest"]
    assert len(rests) == 2
    assert not rests[0].weights.any()                      # 。 is long: all the way to neutral
    assert np.allclose(rests[1].weights, weights(e=0.5))   # a word gap is short: half way


def test_an_unknown_mora_kind_is_named():
    mora = make_mora("ア", "", "a", "vowel")
    mora.kind = "click"
    plan = Timeline([TimedMora(mora, 0.1, 0.1, 0.2, 2, 5)], 0.2, FPS)
    with pytest.raises(HyojoError, match=r"mora 0 \(ア\) has an unknown kind 'click'"):
        mouth_targets(plan)


# ---- snapping -----------------------------------------------------------------------------------

def rest(time):
    return Target(time, np.zeros(len(CHANNELS)), "rest")


def test_snapping_puts_targets_on_whole_increasing_frames():
    targets = snap_targets(mouth_targets(timeline("ウミガメ", rate=8)), FPS)
    frames = [t.frame for t in targets]
    assert frames == sorted(set(frames))
    for t in targets[:-1]:
        assert t.frame == int(np.floor(t.time * FPS + 0.5))


def test_on_a_shared_frame_the_vowel_wins_and_the_closing_neutral_moves_on():
    closure = Target(0.09, np.zeros(len(CHANNELS)), "closure")   # frame 2.16 -> 2
    vowel = Target(0.10, weights(a=1.0), "vowel")                # frame 2.4 -> 2
    hold = Target(0.11, weights(a=0.5), "hold")                  # frame 2.64 -> 3
    held = Target(0.12, weights(a=0.4), "hold")                  # frame 2.88 -> 3: a hold does not beat a hold
    end = rest(0.12)
    kept = snap_targets([rest(0.0), Target(0.05, weights(i=1.0), "vowel"), closure, vowel, hold, held, end], FPS)
    assert [(t.frame, t.kind) for t in kept] == [(0, "rest"), (1, "vowel"), (2, "vowel"), (3, "hold"), (4, "rest")]
    assert kept[2] is vowel and kept[3] is hold and kept[-1] is end


# ---- per-frame weights --------------------------------------------------------------------------

@pytest.mark.parametrize("text, closures", [("アメリカ", 1), ("ウミガメ", 2), ("さんぽ、いっぱい。", 4), ("キネクト", 0)])
@pytest.mark.parametrize("rate", [6.5, 8.0])   # at 8 morae a second a mora is 3 frames
def test_speech_reaches_every_target_and_closures_reach_neutral(text, closures, rate):
    track = mouth_track(timeline(text, rate))
    assert track.frames[0] == 0 and np.array_equal(track.frames, np.arange(track.frames[0], track.frames[-1] + 1))
    assert np.all(track.weights >= -1e-9) and np.all(track.weights.sum(axis=1) <= 1.0 + 1e-9)
    assert not track.weights[0].any() and not track.weights[-1].any()
    for target in track.targets:
        np.testing.assert_allclose(track.weights[frame_of(track, target)], target.weights, atol=1e-12)
    closed = [t for t in track.targets if t.kind == "closure"]
    assert len(closed) == closures and all(not track.weights[frame_of(track, t)].any() for t in closed)


def test_sigmoid_transitions_are_slow_at_the_ends():
    track = mouth_track(timeline("アイ", rate=2.0))   # a long a -> i transition
    a, i = (track.targets[k].frame for k in (1, 2))
    rise = track.weights[a:i + 1, CHANNELS.index("i")]
    steps = np.diff(rise)
    assert np.all(steps > 0) and steps[0] < steps[len(steps) // 2] and steps[-1] < steps[len(steps) // 2]
    linear = mouth_track(timeline("アイ", rate=2.0), easing="linear").weights[a:i + 1, CHANNELS.index("i")]
    np.testing.assert_allclose(np.diff(linear), 1.0 / (i - a))


def test_a_smile_is_layered_without_opening_the_jaw_twice():
    plan = timeline("アメリカ")
    plain = mouth_track(plan).weights
    half = mouth_track(plan, smile=0.5).weights
    smile = CHANNELS.index("smile_closed")
    others = [k for k in range(len(CHANNELS)) if k != smile]
    np.testing.assert_allclose(half[:, others], 0.5 * plain[:, others])
    np.testing.assert_allclose(half[:, smile], 0.5 * plain[:, smile] + 0.5)
    assert np.all(half.sum(axis=1) <= 1.0 + 1e-9)
    full = mouth_track(plan, smile=np.ones(len(plain))).weights
    assert np.allclose(full[:, smile], 1.0) and not full[:, others].any()


def test_nothing_to_say():
    with pytest.raises(HyojoError, match="nothing to say"):
        mouth_track(Timeline([], 0.0, FPS))


# ---- held expressions ---------------------------------------------------------------------------

def test_expression_track_ramps_in_holds_and_ramps_out():
    track = expression_track("smile_open", hold_seconds=1.0, fps=FPS, ramp_seconds=0.5)
    assert [(t.frame, t.kind) for t in track.targets] == [(0, "rest"), (12, "vowel"), (36, "vowel"), (48, "rest")]
    w = track.weights[:, CHANNELS.index("smile_open")]
    assert np.array_equal(track.frames, np.arange(49))
    assert w[0] == 0.0 and w[-1] == 0.0 and np.all(w[12:37] == 1.0)
    assert np.all(np.diff(w[:13]) > 0) and np.all(np.diff(w[36:]) < 0)
    np.testing.assert_allclose(w[:13], w[36:][::-1])                  # eased out as it was eased in
    assert not np.delete(track.weights, CHANNELS.index("smile_open"), axis=1).any()


def test_expression_track_names_an_unknown_expression():
    with pytest.raises(HyojoError, match=r"unknown expression 'grin' \(use a, i, u"):
        expression_track("grin", 1.0, FPS)
