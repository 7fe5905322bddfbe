"""The expression model in Python: build from a database, save/load .hyojo, generate, classify.

A thin layer over the native model: it checks shapes, names the offending input in errors and
converts results to numpy arrays of shape (V, 3) or (frames, V, 3).
"""
import os

import numpy as np

from ... import native
from ..errors import HyojoError, native_call
from ..progress import scaled

METHODS = ("rbf", "linear", "lda")
EASINGS = ("sigmoid", "linear")
DEFAULT_VARIANCE = 0.98  # explained variance that picks the number of PCA components
READING_SHARE = 0.3      # of build_model_from_folder's progress bar: reading meshes, before the fit


class Model:
    def __init__(self, native_model):
        self._m = native_model

    # ---- construction ----
    @classmethod
    def load(cls, path):
        return cls(native_call(native.load().Model.load, os.fspath(path)))

    def save(self, path):
        native_call(self._m.save, os.fspath(path))

    # ---- what it is ----
    @property
    def vertex_count(self):
        return self._m.vertex_count

    @property
    def components(self):
        """K, the number of PCA modes."""
        return self._m.components

    @property
    def expressions(self):
        return list(self._m.expressions)

    @property
    def method(self):
        return self._m.method

    @property
    def mean_displacement(self):
        return self._m.mean_displacement

    @property
    def basis(self):
        return self._m.basis

    @property
    def template_vertices(self):
        """The database's mean neutral face (V, 3): the template new faces are registered with."""
        return self._m.template_vertices

    @property
    def faces(self):
        return self._m.face_offsets, self._m.face_indices

    @property
    def landmarks(self):
        return dict(zip(self._m.landmark_names, self._m.landmark_positions.tolist()))

    def info(self):
        transfer = {}
        for e in self.expressions:
            t = self._m.transfer_info(e)
            transfer[e] = {k: (float(v) if not isinstance(v, np.ndarray) else None) for k, v in t.items()
                           if k not in ("centroid", "direction")}
        return {
            "format_version": int(native.load().model_format_version),
            "vertices": self.vertex_count,
            "expressions": self.expressions,
            "subjects": list(self._m.subjects),
            "samples_per_expression": dict(zip(self.expressions, self._m.samples_per_expression)),
            "method": self.method,
            "components": self._m.components,
            "explained_variance": self._m.explained_variance,
            "classifier": {"cv_accuracy": self._m.classifier_cv_accuracy, **self._m.classifier_params},
            "transfer": transfer,
            "faces": len(self._m.face_offsets) - 1,
            "landmarks": len(self._m.landmark_names),
        }

    # ---- generation (paper eq. 3) ----
    def _face(self, face, what="face"):
        face = np.asarray(face, dtype=np.float32)
        if face.size != 3 * self.vertex_count:
            raise HyojoError("%s has %d vertices, the model's template has %d; register it to the template first"
                             % (what, face.size // 3, self.vertex_count))
        return face.reshape(-1, 3)

    def _expression(self, name):
        if name != "neutral" and name not in self.expressions:
            raise HyojoError("unknown expression %r (the model knows neutral, %s)" % (name, ", ".join(self.expressions)))
        return name

    def displacement(self, expression, strength=1.0):
        """D(expr, q) = S-bar + U (f-bar + q delta w): (V, 3) displacement from neutral."""
        return native_call(self._m.target_displacement, self._expression(expression), float(strength))

    def displacement_at(self, expression, strength, progress):
        """The displacement at progress p in [0, 1] of the way to D(expr, q); for RBF models it follows
        the curved transfer path, so it is not p * D."""
        return native_call(self._m.displacement_at, self._expression(expression), float(strength), float(progress))

    def key_positions(self, expression, strength, basis, frame, out, binding=None, scratch=None):
        """out[:] = basis + D(expr, q) carried onto a face, in one native pass, and returns out:
        `frame` (3, 3) turns the model's frame into the face's; `binding` (bound vertices (N, 3) int32,
        weights (N, 3), falloff (N,)) carries it across a face of another topology, None for the
        template's own. `basis` and `out` are (N, 3) float32; out may be basis. `scratch`, a float32
        array of 3 x the template's vertices, is the pass's working space when given (a slider keeps
        one between moves), else the pass allocates its own."""
        bound = (None, None, None) if binding is None else tuple(binding)
        native_call(native.load().expression_key_positions, self._m, self._expression(expression), float(strength),
                    basis, frame, out, *bound, scratch)
        return out

    def carried_rows(self, frame, face_vertices, binding=None):
        """(K+1, 3N) float32: the mean displacement and the K basis rows framed and carried onto a
        face (frame and binding as for key_positions), for key_positions_from_rows."""
        bound = (None, None, None) if binding is None else tuple(binding)
        return native_call(native.load().carried_model_rows, self._m, frame, int(face_vertices), *bound)

    def key_positions_from_rows(self, expression, strength, rows, basis, out):
        """As key_positions, from carried_rows' rows: one streaming pass over K+2 arrays of the face's
        size, cheaper than carrying the displacement on every call when K is small."""
        native_call(native.load().face_space_key_positions, self._m, self._expression(expression), float(strength),
                    rows, basis, out)
        return out

    def generate(self, face, expression, strength=1.0):
        return native_call(self._m.generate, self._face(face), self._expression(expression), float(strength))

    def sequence(self, face, expression, strength=1.0, frames=24, easing="sigmoid", a=None):
        """Frames 0..F from neutral to the expression: (F+1, V, 3)."""
        return native_call(self._m.sequence, self._face(face), self._expression(expression), float(strength),
                           int(frames), easing, float(native.load().default_sigmoid_a if a is None else a))

    def transition(self, face, from_expression, to_expression, strength=1.0, frames=12, easing="sigmoid",
                   a=None, to_strength=None):
        """Frames 0..F from one expression into the next (vowel to vowel): (F+1, V, 3)."""
        return native_call(self._m.transition, self._face(face), self._expression(from_expression),
                           float(strength), self._expression(to_expression),
                           float(strength if to_strength is None else to_strength), int(frames), easing,
                           float(native.load().default_sigmoid_a if a is None else a))

    # ---- classification ----
    def classify(self, neutral, face):
        """Probabilities of each expression for `face` relative to the same person's `neutral`."""
        d = self._face(face, "face") - self._face(neutral, "neutral")
        p = native_call(self._m.classify, d)
        return dict(zip(self.expressions, (float(x) for x in p)))


def build_model(db, method="rbf", components=0, variance=DEFAULT_VARIANCE, C=0.0, gamma=0.0, delta=0.0,
                folds=5, progress=None):
    """Fit PCA, transfer vectors and classifier to a loaded Database."""
    if method not in METHODS:
        raise HyojoError("unknown method %r (use %s)" % (method, ", ".join(METHODS)))
    if components < 0:
        raise HyojoError("components must be 0 (choose by variance) or a positive number, got %d" % components)
    v = db.vertex_count
    m = native_call(native.load().Model.build,
                    db.expressions.reshape(len(db.expressions), 3 * v),
                    db.neutrals.reshape(len(db.neutrals), 3 * v),
                    db.subject_of.tolist(), db.expression_of.tolist(), list(db.subjects),
                    method=method, components=int(components), variance=float(variance), C=float(C),
                    gamma=float(gamma), delta=float(delta), folds=int(folds), progress=progress)
    names = list(db.landmarks) if db.landmarks else []
    positions = np.array([db.landmarks[n] for n in names], np.float32).reshape(-1, 3)
    native_call(m.set_template, db.topology.face_offsets, db.topology.face_indices, names, positions)
    return Model(m)


def build_model_from_folder(root, progress=None, **options):
    from .database import load_database
    db = load_database(root, progress=scaled(progress, 0.0, READING_SHARE))
    return build_model(db, progress=scaled(progress, READING_SHARE, 1.0), **options), db

