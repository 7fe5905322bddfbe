"""Sample people drawn from the face pack: an identity, the paper's eight expressions as each
person makes them, and skin colours.

Real people do not make a vowel the same way: one opens the jaw wide, another barely; one smiles
lopsided. Each person therefore gets, on top of the recipe below (ICT shape name -> weight; a name
without _L/_R means both sides), an articulation gain, a jitter per weight, a left/right lean and
a little leakage of other mouth shapes. Person k is the same whatever else is drawn (its own
random stream from the seed and k).
"""
from dataclasses import dataclass

import numpy as np

from ..expressions import ALL_EXPRESSIONS

RECIPES = {
    "neutral": {},
    "a": {"jawOpen": .52, "mouthLowerDown": .28, "mouthUpperUp": .12, "mouthStretch": .08},
    "i": {"jawOpen": .10, "mouthStretch": .50, "mouthSmile": .22, "mouthUpperUp": .12, "mouthLowerDown": .18},
    "u": {"jawOpen": .08, "mouthPucker": .78, "mouthFunnel": .30},
    "e": {"jawOpen": .28, "mouthStretch": .38, "mouthLowerDown": .28, "mouthUpperUp": .12, "mouthSmile": .08},
    "o": {"jawOpen": .32, "mouthFunnel": .50, "mouthPucker": .35, "mouthLowerDown": .06},
    "smile_closed": {"mouthSmile": .78, "cheekSquint": .38, "eyeSquint": .22, "mouthPress": .12},
    "smile_open": {"mouthSmile": .82, "jawOpen": .42, "mouthUpperUp": .28, "mouthLowerDown": .28,
                   "cheekSquint": .42, "eyeSquint": .28, "mouthStretch": .08},
}
GAIN_LOG_SD = 0.15        # articulation gain ~ lognormal: how far this person moves overall
JITTER_LOG_SD = 0.20      # each recipe weight, per person and expression
LEAN_SD = 0.05            # _L * (1 + d), _R * (1 - d)
LEAK_SHAPES, LEAK_MAX = 3, 0.04
# Shapes that may leak in. mouthClose is left out: it corrects jawOpen and, alone, pushes the
# lower lip into the upper one.
LEAK_POOL = ("cheekPuff", "cheekSquint", "mouthDimple", "mouthFrown", "mouthFunnel", "mouthPress", "mouthPucker",
             "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper", "mouthSmile", "mouthStretch",
             "mouthUpperUp", "mouthLowerDown")
IDENTITY_MODES = 60       # all the pack keeps
SKIN_TONES = np.array([[0.80, 0.62, 0.52], [0.72, 0.53, 0.42], [0.60, 0.42, 0.32], [0.86, 0.70, 0.60],
                       [0.45, 0.30, 0.22]])
LIP_COLOUR = np.array([0.62, 0.30, 0.30])
BROW_COLOUR = np.array([0.20, 0.14, 0.10])
MOUTH_INSIDE_COLOUR = np.array([0.30, 0.08, 0.08])


@dataclass(frozen=True)
class Person:
    index: int
    identity: np.ndarray      # (K,) identity weights, standard deviations
    expressions: dict         # expression -> {ICT shape name: weight}
    tone: np.ndarray          # (3,) skin colour


def _both_sides(name, names):
    return [name + side for side in ("_L", "_R") if name + side in names] or ([name] if name in names else [])


def draw_person(pack, seed, index):
    """Person `index` of the sample drawn with `seed` (independent of how many are drawn)."""
    rng = np.random.default_rng([seed, index])
    names = set(pack.expression_names)
    identity = rng.standard_normal(min(IDENTITY_MODES, pack.identity_mode_count))
    gain = rng.lognormal(0.0, GAIN_LOG_SD)
    lean = rng.normal(0.0, LEAN_SD)
    expressions = {}
    for expression in ALL_EXPRESSIONS:
        weights = {}
        for base, w in RECIPES[expression].items():
            jitter = rng.lognormal(0.0, JITTER_LOG_SD)
            for name in _both_sides(base, names):
                side = 1 + lean if name.endswith("_L") else 1 - lean if name.endswith("_R") else 1.0
                weights[name] = w * gain * jitter * side
        if expression != "neutral":
            pool = [n for base in LEAK_POOL for n in _both_sides(base, names) if n not in weights]
            for name in rng.choice(pool, LEAK_SHAPES, replace=False):
                weights[str(name)] = rng.uniform(0.0, LEAK_MAX)
        expressions[expression] = {n: float(np.clip(w, 0.0, 1.0)) for n, w in weights.items()}
    tone = SKIN_TONES[rng.integers(len(SKIN_TONES))] * rng.uniform(0.92, 1.05, 3)
    return Person(index, identity, expressions, np.clip(tone, 0, 1))


def skin_colours(pack, person, vertices):
    """Per-vertex colours (S, 3) of the skin: the person's tone, redder lips, darker brows, a dark
    mouth inside. Regions come from the landmarks of the neutral face, so they follow the person."""
    skin = pack.skin_vertex_count
    v = np.asarray(vertices[:skin], np.float64)
    lm = pack.landmarks(vertices)
    colours = np.tile(person.tone, (skin, 1))
    front = v[:, 2] > np.percentile(v[:, 2], 40)
    lips = _inside_polygon(v[:, :2], np.array([lm["lm%02d" % i][:2] for i in range(48, 60)])) & front
    colours[lips] = 0.55 * colours[lips] + 0.45 * LIP_COLOUR
    for brow in (range(17, 22), range(22, 27)):
        line = np.array([lm["lm%02d" % i] for i in brow])
        near = _distance_to_polyline(v, line) < 0.35
        colours[near & front] = 0.35 * colours[near & front] + 0.65 * BROW_COLOUR
    first, end = pack.regions["mouth_socket"]
    colours[first:end] = MOUTH_INSIDE_COLOUR
    return colours.astype(np.float32)


def _inside_polygon(points, polygon):
    """Even-odd rule, vectorised over points."""
    inside = np.zeros(len(points), bool)
    x, y = points[:, 0], points[:, 1]
    for (x0, y0), (x1, y1) in zip(polygon, np.roll(polygon, -1, axis=0)):
        crosses = (y0 > y) != (y1 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            at = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= crosses & (x < at)
    return inside


def _distance_to_polyline(points, line):
    best = np.full(len(points), np.inf)
    for a, b in zip(line[:-1], line[1:]):
        ab = b - a
        t = np.clip(((points - a) @ ab) / max(ab @ ab, 1e-12), 0, 1)
        best = np.minimum(best, np.linalg.norm(points - (a + t[:, None] * ab), axis=1))
    return best
