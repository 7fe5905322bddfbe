"""The native core's easing curves for whole arrays of times (numpy), for keying timelines."""
from functools import lru_cache

import numpy as np

from .. import native
from .errors import HyojoError

# Below this coefficient the rescaled sigmoid differs from a straight line by less than float
# precision, and its rescaling would divide by almost nothing.
LINEAR_BELOW_A = 1e-4


def native_a():
    """The paper's default sigmoid coefficient, from the native core (one definition)."""
    return native.load().default_sigmoid_a


def ease_array(t, easing="sigmoid", a=None):
    """Vectorised hyojo::ease: linear, or the paper's sigmoid 1/(1+exp(-a(t-1/2))) rescaled to run
    exactly from 0 to 1 (the numpy form of native/core/src/hyojo/model/easing.cpp)."""
    t = np.clip(np.asarray(t, float), 0.0, 1.0)
    if easing == "linear":
        return t
    if easing != "sigmoid":
        raise HyojoError("unknown easing %r (use linear or sigmoid)" % easing)
    a = float(native_a() if a is None else a)
    if not a > 0 or not np.isfinite(a):
        raise HyojoError("sigmoid coefficient a must be a positive number, got %r" % a)
    if a < LINEAR_BELOW_A:
        return t
    lo, hi = 1 / (1 + np.exp(a / 2)), 1 / (1 + np.exp(-a / 2))
    out = (1 / (1 + np.exp(-a * (t - 0.5))) - lo) / (hi - lo)
    out[t == 0.0] = 0.0
    out[t == 1.0] = 1.0
    return out


# Flat Bezier handles: an animator's ease in/out. Blender shortens handles that overlap their
# neighbour's, so each may reach at most half its segment.
MAX_HANDLE_SHARE = 0.5
_BEZIER_SAMPLES = 2001
_HANDLE_STEPS = 101


def flat_bezier_curve(handle_share, samples=_BEZIER_SAMPLES):
    """(x, y) along the cubic Bezier from (0, 0) to (1, 1) whose handles are flat and reach
    `handle_share` of the segment: (share, 0) and (1 - share, 1). A column of shares gives a row
    of samples per share."""
    u = np.linspace(0.0, 1.0, samples)
    b1, b2, b3 = 3 * (1 - u) ** 2 * u, 3 * (1 - u) * u ** 2, u ** 3
    return b1 * handle_share + b2 * (1 - handle_share) + b3, b2 + b3


def sigmoid_bezier_handle(a=None):
    """(handle share, max deviation): the flat handle length (a share of each segment) whose Bezier
    is nearest the rescaled sigmoid in the largest difference, and that difference (a share of the
    transition). Flat handles keep an edited key from overshooting its neighbours."""
    return _sigmoid_bezier_handle(float(native_a() if a is None else a))


# Remembered per coefficient: a script keys thousands of transitions with a handful of coefficients.
@lru_cache(maxsize=4096)
def _sigmoid_bezier_handle(a):
    shares = np.linspace(0.0, MAX_HANDLE_SHARE, _HANDLE_STEPS)
    x, y = flat_bezier_curve(shares[:, None])   # every candidate at once: one row each
    deviations = np.abs(y - ease_array(x, "sigmoid", a)).max(axis=1)
    best = int(np.argmin(deviations))   # the shortest handle of the nearest, as a search from 0 finds
    return float(shares[best]), float(deviations[best])
