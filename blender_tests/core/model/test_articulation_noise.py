"""The articulation-noise curve on made-up classes: it starts at the observer's accuracy on the
real shapes, moves with q when the transfer pushes classes apart, and stays flat without it."""
import numpy as np

from hyojo.core.expressions import LEARNT_EXPRESSIONS
from hyojo.core.model.articulation_noise import ArticulationNoiseCurve
from hyojo.core.model.evaluation import NearestMeanObserver, _accuracy, _percent


def test_curve_starts_at_the_real_shapes_and_rises_with_the_push_apart():
    rng = np.random.default_rng(0)
    k, vertices, subjects = len(LEARNT_EXPRESSIONS), 40, 30
    means = rng.normal(size=(k, vertices, 3))
    labels = np.repeat(np.arange(k), subjects)
    spread = 0.3 * np.linalg.norm(means[0] - means[1])  # per coordinate: about as wide as the gaps
    train = means[labels] + rng.normal(scale=spread, size=(len(labels), vertices, 3))
    observer = NearestMeanObserver(train, labels, np.arange(vertices))
    centre = means.mean(axis=0)

    def displacement(e, q):  # the class mean pushed away from the others by q
        c = LEARNT_EXPRESSIONS.index(e)
        return means[c] + q * (means[c] - centre)

    curve = ArticulationNoiseCurve(["pushed", "none"], strengths=(0.0, 1.0, 2.0), scales=(1.0,))
    real_accuracy = []
    for _ in range(20):  # held-out people
        real = {e: means[c] + rng.normal(scale=spread, size=(vertices, 3)) for c, e in enumerate(LEARNT_EXPRESSIONS)}
        real_accuracy += [int(np.argmax(observer.probabilities(real[e]))) == c for c, e in enumerate(LEARNT_EXPRESSIONS)]
        curve.add("pushed", displacement, observer, real)
        curve.add("none", displacement, observer, real, transfer=False)
    report = curve.report(_percent, _accuracy)
    pushed = report["variants"]["pushed"]["1.0"]["accuracy"]
    assert np.isclose(pushed[0], np.mean(real_accuracy)) and pushed[0] < 0.95
    assert pushed[0] < pushed[1] <= pushed[2]
    assert report["variants"]["pushed"]["1.0"]["peak"] == {"q": 2.0, "accuracy": pushed[2]}
    assert report["variants"]["none"]["1.0"]["accuracy"] == [pushed[0]] * 3
