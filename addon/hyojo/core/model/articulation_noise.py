"""An expression observer that does not saturate: generated shapes with people's own articulation.

The model gives every face the same displacement for an expression (at q = 0 the database's class
mean), so a classifier trained on real scans recognises every generated expression: it is built
around those means. People do not articulate at the mean. Here each generated expression of a
held-out subject gets that subject's own deviation added, the difference between their real scan
and the model's q = 0 shape, times a noise scale:

    x(e, q) = D(e, q) + scale * (real_s(e) - D(e, 0))

At scale 1 and q = 0 this is the subject's real scan, so the curve starts at the observer's
real-scan ceiling, and what the transfer vectors add (or cost) with q is measured against it with
the articulation variation real scans show. Scales 2 and 3 stand for viewers for whom expressions
differ less (or people who articulate two or three times as loosely): the ceiling drops and q has
room to act. The grid runs past the paper's usual q = 1, to find where the accuracy stops rising.
"""
import numpy as np

from ..expressions import LEARNT_EXPRESSIONS

NOISE_STRENGTHS = (0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0)
NOISE_SCALES = (1.0, 2.0, 3.0)


class ArticulationNoiseCurve:
    """Confusion counts per variant, noise scale and strength, summed over held-out subjects."""

    def __init__(self, variants, strengths=NOISE_STRENGTHS, scales=NOISE_SCALES):
        k = len(LEARNT_EXPRESSIONS)
        self.strengths, self.scales = tuple(strengths), tuple(scales)
        self.counts = {v: {s: {q: np.zeros((k, k), int) for q in self.strengths} for s in self.scales}
                       for v in variants}

    def add(self, variant, displacement, observer, real_disp, transfer=True):
        """``displacement(e, q)``: the model's generated displacement; ``transfer=False`` ignores q
        (the zeroed transfer vectors), so the curve stays flat at what the class means give."""
        for c, e in enumerate(LEARNT_EXPRESSIONS):
            if real_disp[e] is None:
                continue
            at_mean = displacement(e, 0.0)
            deviation = real_disp[e] - at_mean
            for q in self.strengths:
                shape = displacement(e, q) if transfer and q else at_mean
                for scale in self.scales:
                    chosen = int(np.argmax(observer.probabilities(shape + scale * deviation)))
                    self.counts[variant][scale][q][c, chosen] += 1

    def report(self, percent, accuracy):
        """Per variant and scale: accuracy and per-expression recognition at each q, and the peak."""
        out = {"strengths": list(self.strengths), "scales": list(self.scales), "variants": {}}
        for variant, by_scale in self.counts.items():
            out["variants"][variant] = {}
            for scale, by_q in by_scale.items():
                curve = [accuracy(by_q[q]) for q in self.strengths]
                best = int(np.argmax(curve))  # the first q that reaches the highest accuracy
                out["variants"][variant][str(scale)] = {
                    "accuracy": curve,
                    "per_expression_percent": [np.diag(percent(by_q[q])).tolist() for q in self.strengths],
                    "confusion_percent": {str(q): percent(by_q[q]) for q in self.strengths},
                    "peak": {"q": self.strengths[best], "accuracy": curve[best]}}
        return out
