"""Leave-one-subject-out evaluation with machine observers, after the paper's Tables 1-3.

For every held-out subject, models are built from the other subjects (per method), the held-out
subject's expressions are generated from their neutral at each strength q and compared with
their real scans:

* generation error: per-vertex distance (mm) over the face region, mean and 95th percentile, and
  relative to the size of the true displacement;
* expression observer: nearest class mean on the face region's displacements, trained on the REAL
  displacements of the other subjects (it never sees the model): a 7 x 7 confusion matrix per
  method and strength (rows shown, columns chosen), with the held-out subjects' real expressions as
  the ceiling, and a continuous score: the observer's margin (the signed distance from the shape to
  the nearest boundary of its class, in units of the mean distance between class means);
* the same observer on generated shapes with the held-out subject's own articulation added
  (``articulation_noise``): it does not saturate, so its accuracy shows what q does;
* word observers (``word_observers``): each of the paper's ten words keyed with the generated
  shapes is read by a lip reader (mouth states by frame, edit distance) and by DTW of the
  trajectory, at the default rate, at 8 morae/s and with a smile layered;
* speech numbers (``speech.speech_evidence``): reading accuracy on a corpus, and the alignment
  error on synthetic recordings when its results are given.

The face region is the set of vertices that move: mean displacement over the database at least
REGION_SHARE of the largest (on the ICT corpus: mouth, jaw, cheeks, lower lids).
"""
import numpy as np

from ..expressions import LEARNT_EXPRESSIONS
from ..scan.units import MM_PER_UNIT
from .articulation_noise import ArticulationNoiseCurve
from .model import build_model
from .word_observers import OBSERVERS, PAPER_WORDS, observe_words, word_conditions, word_tracks

REGION_SHARE = 0.1
NO_TRANSFER = "none"  # the real model's class means at every q (transfer vectors zeroed)

# The paper's tables (percent; rows shown, columns chosen; order a i u e o smile_closed smile_open).
PAPER_TABLE_1_MOTION_CAPTURE = [[82, 0, 0, 18, 0, 0, 0], [0, 45, 0, 0, 0, 9, 45], [0, 0, 82, 9, 9, 0, 0],
                                [0, 0, 55, 0, 45, 0, 0], [0, 0, 0, 0, 0, 100, 0], [0, 0, 0, 0, 0, 0, 0],
                                [0, 18, 0, 0, 0, 9, 73]]
PAPER_TABLE_2_TRANSFER = [[91, 0, 0, 0, 9, 0, 0], [0, 45, 0, 9, 0, 45, 0], [0, 0, 65, 15, 20, 0, 0],
                          [60, 0, 0, 40, 0, 0, 0], [0, 0, 48, 0, 52, 0, 0], [0, 0, 0, 0, 0, 100, 0],
                          [0, 9, 0, 0, 0, 0, 91]]
PAPER_TABLE_3_WORDS_DIAGONAL = [96, 84, 82, 74, 82, 68, 86, 94, 62, 62]


def face_region(db):
    d = db.expressions - db.neutrals[db.subject_of]
    size = np.linalg.norm(d, axis=2).mean(axis=0)
    return np.nonzero(size >= REGION_SHARE * size.max())[0]


class NearestMeanObserver:
    """Labels a displacement by the nearest class mean (face region only); probabilities from a
    softmax of negative squared distances scaled by the training spread."""

    def __init__(self, displacements, labels, region):
        self.region = region
        x = displacements[:, region].reshape(len(displacements), -1)
        self.means = np.stack([x[labels == c].mean(axis=0) for c in range(len(LEARNT_EXPRESSIONS))])
        spread = np.mean([((x[labels == c] - self.means[c]) ** 2).sum(axis=1).mean() for c in range(len(self.means))])
        self.temperature = max(spread, 1e-12)
        gaps = [np.linalg.norm(a - b) for i, a in enumerate(self.means) for b in self.means[i + 1:]]
        self.scale = max(float(np.mean(gaps)), 1e-12)

    def margin(self, displacement, label):
        """Signed distance from the shape to the nearest decision boundary of its own class (the
        observer's boundaries are the bisecting planes between class means), divided by the mean
        distance between class means: > 0 recognised, larger = further from being confused."""
        x = displacement[self.region].ravel()
        own = self.means[label]
        distances = []
        for j, other in enumerate(self.means):
            if j != label:
                normal = own - other
                distances.append((((x - other) ** 2).sum() - ((x - own) ** 2).sum()) / (2 * np.linalg.norm(normal)))
        return float(min(distances) / self.scale)

    def probabilities(self, displacement):
        x = displacement[self.region].ravel()
        d2 = ((self.means - x) ** 2).sum(axis=1)
        z = -(d2 - d2.min()) / self.temperature
        p = np.exp(z)
        return p / p.sum()


def evaluate(db, methods=("rbf", "linear", "lda"), strengths=(0.0, 0.5, 1.0, 2.0), words=True, progress=None,
             max_subjects=None, speech=None):
    """Leave-one-subject-out over `db`; returns the report dict (see the module docstring).
    ``speech``: the speech numbers (``speech_evidence.speech_numbers``) to carry in the report."""
    region = face_region(db)
    subjects = db.subjects[:max_subjects] if max_subjects else db.subjects
    tracks = {name: word_tracks(rate, smile) for name, (rate, smile) in word_conditions().items()} if words else {}
    tally = _Tally(methods, strengths, region, MM_PER_UNIT.get(db.units, 1.0), tracks)
    for n, subject in enumerate(subjects):
        tally.hold_out(db, subject)
        if progress:
            progress((n + 1) / len(subjects), "held out %s" % subject)
    report = tally.report(db, len(subjects))
    if speech is not None:
        report["speech"] = speech
    return report


def _percent(matrix):
    """A confusion matrix in percent of each row (rows shown, columns chosen)."""
    rows = matrix.sum(axis=1, keepdims=True)
    return np.round(100.0 * matrix / np.maximum(rows, 1), 1).tolist()


def _accuracy(matrix):
    return float(np.trace(matrix) / max(matrix.sum(), 1))


class _Tally:
    """The observers' counts, margins and generation errors, summed over the held-out subjects."""

    def __init__(self, methods, strengths, region, to_mm, tracks):
        self.methods, self.strengths, self.region = list(methods), strengths, region
        self.to_mm, self.tracks = to_mm, tracks  # condition -> the paper words' key weights; none skips words
        self.variants = self.methods + ([NO_TRANSFER] if methods else [])
        k = len(LEARNT_EXPRESSIONS)
        self.confusion = {v: {q: np.zeros((k, k), int) for q in strengths} for v in self.variants}
        self.score = {v: {q: [] for q in strengths} for v in self.variants}
        self.errors = {v: {q: {"mean_mm": [], "p95_mm": [], "relative": []} for q in strengths} for v in self.variants}
        self.ceiling = np.zeros((k, k), int)
        self.noise_curve = ArticulationNoiseCurve(self.variants)
        n = len(PAPER_WORDS)
        self.word_confusion = {m: {o.name: {c: np.zeros((n, n), int) for c in tracks} for o in OBSERVERS}
                               for m in self.methods}

    def hold_out(self, db, subject):
        """Models from the other subjects, scored on this one's real expressions."""
        s = db.subjects.index(subject)
        train_rows = db.subject_of != s
        displacements = db.expressions - db.neutrals[db.subject_of]
        observer = NearestMeanObserver(displacements[train_rows], db.expression_of[train_rows], self.region)
        neutral = db.expression_mesh(subject, "neutral")
        real = {e: db.expression_mesh(subject, e) for e in LEARNT_EXPRESSIONS}
        real_disp = {e: (real[e] - neutral) if real[e] is not None else None for e in LEARNT_EXPRESSIONS}
        for c, e in enumerate(LEARNT_EXPRESSIONS):
            if real_disp[e] is not None:
                self.ceiling[c, int(np.argmax(observer.probabilities(real_disp[e])))] += 1
        train = db.without([subject])
        for method in self.methods:
            model = build_model(train, method=method)
            for variant in (method, NO_TRANSFER) if method == self.methods[0] else (method,):
                self._generated(variant, model, observer, real_disp)
                self.noise_curve.add(variant, model.displacement, observer, real_disp, transfer=variant != NO_TRANSFER)
            if self.tracks and all(v is not None for v in real_disp.values()):
                self._words(method, model, real_disp)

    def _generated(self, variant, model, observer, real_disp):
        region = self.region
        for q in self.strengths:
            for c, e in enumerate(LEARNT_EXPRESSIONS):
                if real_disp[e] is None:
                    continue
                d = model.displacement(e, 0.0 if variant == NO_TRANSFER else q)
                self.confusion[variant][q][c, int(np.argmax(observer.probabilities(d)))] += 1
                self.score[variant][q].append(observer.margin(d, c))
                dist = np.linalg.norm(d[region] - real_disp[e][region], axis=1) * self.to_mm
                errors = self.errors[variant][q]
                errors["mean_mm"].append(float(dist.mean()))
                errors["p95_mm"].append(float(np.percentile(dist, 95)))
                errors["relative"].append(float(np.linalg.norm(d[region] - real_disp[e][region])
                                                / max(np.linalg.norm(real_disp[e][region]), 1e-12)))

    def _words(self, method, model, real_disp):
        """Each word keyed with the generated shapes, read by every word observer."""
        gen = np.stack([model.displacement(e, 1.0)[self.region].ravel() for e in LEARNT_EXPRESSIONS])
        ref = np.stack([real_disp[e][self.region].ravel() for e in LEARNT_EXPRESSIONS])
        observe_words(ref, gen, self.tracks, self.word_confusion[method])

    def report(self, db, held_out):
        strengths, variants = self.strengths, self.variants
        report = {
            "database": {"root": db.root, "subjects": len(db.subjects), "held_out": held_out,
                         "region_vertices": int(len(self.region)), "units": db.units},
            "expressions": list(LEARNT_EXPRESSIONS), "methods": self.methods, "strengths": list(strengths),
            "ceiling_real_expressions": {"confusion_percent": _percent(self.ceiling),
                                         "accuracy": _accuracy(self.ceiling)},
            "observer": {v: {str(q): {"confusion_percent": _percent(self.confusion[v][q]),
                                      "accuracy": _accuracy(self.confusion[v][q]),
                                      "mean_margin": float(np.mean(self.score[v][q])) if self.score[v][q] else None}
                             for q in strengths} for v in variants},
            "generation_error": {v: {str(q): {key: float(np.mean(vals)) if vals else None
                                              for key, vals in self.errors[v][q].items()} for q in strengths}
                                 for v in variants},
            "paper": {"table1_motion_capture_percent": PAPER_TABLE_1_MOTION_CAPTURE,
                      "table2_impression_transfer_percent": PAPER_TABLE_2_TRANSFER,
                      "table3_words_diagonal_percent": PAPER_TABLE_3_WORDS_DIAGONAL},
        }
        report["articulation_noise"] = self.noise_curve.report(_percent, _accuracy)
        if self.tracks:
            report["words"] = {"words": PAPER_WORDS, "observers": [o.name for o in OBSERVERS],
                               "conditions": {c: {"morae_per_second": r, "smile": s}
                                              for c, (r, s) in word_conditions().items() if c in self.tracks},
                               **{m: {o: {c: {"confusion_percent": _percent(matrix), "accuracy": _accuracy(matrix)}
                                          for c, matrix in by_condition.items()}
                                      for o, by_condition in self.word_confusion[m].items()}
                                  for m in self.methods}}
        return report
