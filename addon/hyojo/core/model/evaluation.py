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
* word observer: each of the paper's ten words is keyed with Hyojo's speech plan twice, once with
  the generated shapes and once with the subject's real shapes (the references); a clip is
  labelled by the reference nearest to it by dynamic time warping of the face-region trajectory.

The face region is the set of vertices that move: mean displacement over the database at least
REGION_SHARE of the largest (on the ICT corpus: mouth, jaw, cheeks, lower lids).
"""
import numpy as np

from ..expressions import LEARNT_EXPRESSIONS
from .model import build_model

PAPER_WORDS = ["大学", "アメリカ", "イタリア", "キネクト", "ウミガメ", "ブラジル", "映像", "エジプト", "ソビエト", "法政"]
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


def _dtw(a, b):
    """Dynamic-time-warping distance between two trajectories (frames x features)."""
    cost = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2))
    n, m = cost.shape
    acc = np.full((n + 1, m + 1), np.inf)
    acc[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            acc[i, j] = cost[i - 1, j - 1] + min(acc[i - 1, j], acc[i, j - 1], acc[i - 1, j - 1])
    return acc[n, m] / (n + m)


def word_tracks(fps=24):
    """The speech plan's per-frame key weights (frames x 7) for each paper word."""
    from ..speech.morae import text_to_morae
    from ..speech.mouth_plan import LEAD_SECONDS, mouth_track
    from ..speech.timing import plan_timing
    return [mouth_track(plan_timing(text_to_morae(w), fps=fps, start=LEAD_SECONDS)).weights for w in PAPER_WORDS]


def evaluate(db, methods=("rbf", "linear", "lda"), strengths=(0.0, 0.5, 1.0, 2.0), words=True, progress=None,
             max_subjects=None):
    """Leave-one-subject-out over `db`; returns the report dict (see the module docstring)."""
    region = face_region(db)
    labels_all = db.expression_of
    disp_all = db.expressions - db.neutrals[db.subject_of]
    subjects = db.subjects[:max_subjects] if max_subjects else db.subjects
    variants = list(methods) + ([NO_TRANSFER] if methods else [])
    k = len(LEARNT_EXPRESSIONS)
    confusion = {v: {q: np.zeros((k, k), int) for q in strengths} for v in variants}
    score = {v: {q: [] for q in strengths} for v in variants}
    errors = {v: {q: {"mean_mm": [], "p95_mm": [], "relative": []} for q in strengths} for v in variants}
    ceiling = np.zeros((k, k), int)
    tracks = word_tracks() if words else []
    word_confusion = {v: np.zeros((len(PAPER_WORDS), len(PAPER_WORDS)), int) for v in methods}
    to_mm = 10.0 if db.units == "cm" else 1.0
    for n, subject in enumerate(subjects):
        s = db.subjects.index(subject)
        train = db.without([subject])
        train_rows = db.subject_of != s
        observer = NearestMeanObserver(disp_all[train_rows], labels_all[train_rows], region)
        real = {e: db.expression_mesh(subject, e) for e in LEARNT_EXPRESSIONS}
        neutral = db.expression_mesh(subject, "neutral")
        for c, e in enumerate(LEARNT_EXPRESSIONS):
            if real[e] is not None:
                ceiling[c, int(np.argmax(observer.probabilities(real[e] - neutral)))] += 1
        real_disp = {e: (real[e] - neutral) if real[e] is not None else None for e in LEARNT_EXPRESSIONS}
        for method in methods:
            model = build_model(train, method=method)
            for variant in (method, NO_TRANSFER) if method == methods[0] else (method,):
                for q in strengths:
                    for c, e in enumerate(LEARNT_EXPRESSIONS):
                        if real_disp[e] is None:
                            continue
                        d = model.displacement(e, 0.0 if variant == NO_TRANSFER else q)
                        p = observer.probabilities(d)
                        confusion[variant][q][c, int(np.argmax(p))] += 1
                        score[variant][q].append(observer.margin(d, c))
                        dist = np.linalg.norm(d[region] - real_disp[e][region], axis=1) * to_mm
                        errors[variant][q]["mean_mm"].append(float(dist.mean()))
                        errors[variant][q]["p95_mm"].append(float(np.percentile(dist, 95)))
                        errors[variant][q]["relative"].append(
                            float(np.linalg.norm(d[region] - real_disp[e][region]) / max(np.linalg.norm(real_disp[e][region]), 1e-12)))
            if words and all(v is not None for v in real_disp.values()):
                gen = np.stack([model.displacement(e, 1.0)[region].ravel() for e in LEARNT_EXPRESSIONS])
                ref = np.stack([real_disp[e][region].ravel() for e in LEARNT_EXPRESSIONS])
                # Trajectories in the 7-D space of the subject's real expressions (least squares).
                basis = np.linalg.pinv(ref.T)
                references = [(w @ ref) @ basis.T for w in tracks]
                for i, w in enumerate(tracks):
                    clip = (w @ gen) @ basis.T
                    word_confusion[method][i, int(np.argmin([_dtw(clip, r) for r in references]))] += 1
        if progress:
            progress((n + 1) / len(subjects), "held out %s" % subject)

    def pct(m):
        rows = m.sum(axis=1, keepdims=True)
        return np.round(100.0 * m / np.maximum(rows, 1), 1).tolist()

    report = {
        "database": {"root": db.root, "subjects": len(db.subjects), "held_out": len(subjects),
                     "region_vertices": int(len(region)), "units": db.units},
        "expressions": list(LEARNT_EXPRESSIONS), "methods": list(methods), "strengths": list(strengths),
        "ceiling_real_expressions": {"confusion_percent": pct(ceiling),
                                     "accuracy": float(np.trace(ceiling) / max(ceiling.sum(), 1))},
        "observer": {v: {str(q): {"confusion_percent": pct(confusion[v][q]),
                                  "accuracy": float(np.trace(confusion[v][q]) / max(confusion[v][q].sum(), 1)),
                                  "mean_margin": float(np.mean(score[v][q])) if score[v][q] else None}
                         for q in strengths} for v in variants},
        "generation_error": {v: {str(q): {key: float(np.mean(vals)) if vals else None
                                          for key, vals in errors[v][q].items()} for q in strengths}
                             for v in variants},
        "paper": {"table1_motion_capture_percent": PAPER_TABLE_1_MOTION_CAPTURE,
                  "table2_impression_transfer_percent": PAPER_TABLE_2_TRANSFER,
                  "table3_words_diagonal_percent": PAPER_TABLE_3_WORDS_DIAGONAL},
    }
    if words:
        report["words"] = {"words": PAPER_WORDS,
                           **{m: {"confusion_percent": pct(word_confusion[m]),
                                  "accuracy": float(np.trace(word_confusion[m]) / max(word_confusion[m].sum(), 1))}
                              for m in methods}}
    return report
