"""Two machine observers of the paper's ten spoken words (Table 3), and the clips they watch.

Each word is keyed with Hyojo's speech plan on a held-out subject twice: with the model's generated
shapes (the clip) and with the subject's own real expression shapes (the reference, what that
person's face would do). An observer labels the clip with the word whose reference it is nearest:

* ``LipReader`` reads lips: every frame is decoded into a mouth state, the vowel whose real shape
  it points at (cosine over the face region, after taking away the rest face the viewer sees
  before the word starts) or ``-`` when the mouth is near its rest (closed lips, since the plan
  closes m/b/p through the neutral mouth, and the rests around the word). Repeats collapse, and
  the word is the one whose decoded reference is nearest by edit distance; a tie goes to the
  reference whose per-frame states differ least from the clip's (by their own edit distance).
* ``DtwObserver`` compares whole trajectories: both are projected onto the subject's real
  expressions (least squares) and the reference nearest by dynamic time warping wins.

Words are keyed at several conditions (``WORD_CONDITIONS``): the default speaking rate, fast
conversation at 8 morae/s, and a smile layered at s = 0.5 (which halves the speech's amplitude).
"""
import numpy as np

from ..expressions import LEARNT_EXPRESSIONS
from ..speech.reading_eval import levenshtein_alignment

PAPER_WORDS = ["大学", "アメリカ", "イタリア", "キネクト", "ウミガメ", "ブラジル", "映像", "エジプト", "ソビエト", "法政"]
FAST_MORAE_PER_SECOND = 8.0   # everyday conversation; the plan's default (6.5) is the slow end of natural
LAYERED_SMILE = 0.5
VOWELS = "aiueo"
REST_STATE = "-"
# A frame is "near rest" when its displacement from the rest face is below this share of the
# subject's smallest real vowel (on the ICT corpus the smallest is i, 0.3-0.45 of a).
REST_SHARE = 0.3


def word_conditions():
    """Name -> (morae per second, smile strength); the default rate is the speech plan's."""
    from ..speech.timing import MORAE_PER_SECOND_DEFAULT
    return {"default": (MORAE_PER_SECOND_DEFAULT, 0.0), "fast": (FAST_MORAE_PER_SECOND, 0.0),
            "smile": (MORAE_PER_SECOND_DEFAULT, LAYERED_SMILE)}


def word_tracks(rate=None, smile=0.0, fps=24):
    """The speech plan's per-frame key weights (frames x 7) for each paper word, read as the paper
    spells them (映像 e i o u), so the evaluation repeats the paper's."""
    from ..speech.morae import text_to_morae
    from ..speech.mouth_plan import LEAD_SECONDS, mouth_track
    from ..speech.timing import MORAE_PER_SECOND_DEFAULT, plan_timing
    rate = MORAE_PER_SECOND_DEFAULT if rate is None else rate
    return [mouth_track(plan_timing(text_to_morae(w, spelling=True), rate=rate, fps=fps, start=LEAD_SECONDS),
                        smile=smile or None).weights for w in PAPER_WORDS]


def dtw_distance(a, b):
    """Dynamic-time-warping distance between two trajectories (frames x features), normalised by
    the path length bound n + m. The cells of one anti-diagonal depend only on the two before it,
    so each diagonal is one vector step."""
    cost = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2))
    n, m = cost.shape
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for k in range(2, n + m + 1):
        i = np.arange(max(1, k - m), min(n, k - 1) + 1)
        j = k - i
        acc[i, j] = cost[i - 1, j - 1] + np.minimum(np.minimum(acc[i - 1, j], acc[i, j - 1]), acc[i - 1, j - 1])
    return acc[n, m] / (n + m)


class DtwObserver:
    """The nearest reference by DTW of the trajectories in the space of the subject's real shapes."""
    name = "dtw"

    def __init__(self, real_shapes):
        self.real = real_shapes                       # (7, F): the subject's real displacements
        self.basis = np.linalg.pinv(real_shapes.T)    # (7, F): least-squares coordinates

    def prepare(self, weights):
        return (weights @ self.real) @ self.basis.T

    def choose(self, clip_weights, clip_shapes, references):
        clip = (clip_weights @ clip_shapes) @ self.basis.T
        return int(np.argmin([dtw_distance(clip, r) for r in references]))


class LipReader:
    """Decodes frames into mouth states against the subject's own real vowels, then the word by
    edit distance between collapsed state sequences (see the module docstring)."""
    name = "lip_reading"

    def __init__(self, real_shapes):
        self.real = real_shapes
        vowels = real_shapes[[LEARNT_EXPRESSIONS.index(v) for v in VOWELS]]
        sizes = np.linalg.norm(vowels, axis=1)
        self.directions = vowels / np.maximum(sizes[:, None], 1e-12)
        self.rest_size = REST_SHARE * float(sizes.min())

    def frame_states(self, frames):
        """One state per frame of a clip (frames x F displacements from the neutral face)."""
        moved = frames - frames[0]  # the face before the word starts is the viewer's rest
        size = np.linalg.norm(moved, axis=1)
        nearest = np.argmax(moved @ self.directions.T, axis=1)  # cosine: the size is common to all
        return [REST_STATE if s < self.rest_size else VOWELS[k] for s, k in zip(size, nearest)]

    def read(self, frames):
        """(collapsed states, per-frame states)."""
        states = self.frame_states(frames)
        return [s for k, s in enumerate(states) if k == 0 or s != states[k - 1]], states

    def prepare(self, weights):
        return self.read(weights @ self.real)

    def choose(self, clip_weights, clip_shapes, references):
        collapsed, states = self.read(clip_weights @ clip_shapes)
        distances = [levenshtein_alignment(collapsed, r[0])[0] for r in references]
        tied = [k for k, d in enumerate(distances) if d == min(distances)]
        if len(tied) == 1:
            return tied[0]
        return min(tied, key=lambda k: levenshtein_alignment(states, references[k][1])[0])


OBSERVERS = (LipReader, DtwObserver)


def observe_words(real_shapes, generated_shapes, tracks_by_condition, confusions):
    """Adds one held-out subject's clips to ``confusions[observer][condition]`` (10 x 10 counts,
    rows shown, columns chosen). Shapes are (7, F) face-region displacements."""
    # float64 like the key weights: a mixed float32 product misses BLAS and is 30x slower
    real_shapes, generated_shapes = np.asarray(real_shapes, float), np.asarray(generated_shapes, float)
    for observer_class in OBSERVERS:
        observer = observer_class(real_shapes)
        for condition, tracks in tracks_by_condition.items():
            references = [observer.prepare(w) for w in tracks]
            matrix = confusions[observer.name][condition]
            for i, w in enumerate(tracks):
                matrix[i, observer.choose(w, generated_shapes, references)] += 1
