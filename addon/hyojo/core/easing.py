"""The native core's easing curves for whole arrays of times (numpy), for keying timelines."""
import numpy as np

from .. import native
from .errors import HyojoError

# Below this coefficient the rescaled sigmoid differs from a straight line by less than float
# precision, and its rescaling would divide by almost nothing.
LINEAR_BELOW_A = 1e-4


def ease_array(t, easing="sigmoid", a=None):
    """Vectorised hyojo::ease: linear, or the paper's sigmoid 1/(1+exp(-a(t-1/2))) rescaled to run
    exactly from 0 to 1 (the numpy form of native/core/src/hyojo/model/easing.cpp)."""
    t = np.clip(np.asarray(t, float), 0.0, 1.0)
    if easing == "linear":
        return t
    if easing != "sigmoid":
        raise HyojoError("unknown easing %r (use linear or sigmoid)" % easing)
    a = float(native.load().default_sigmoid_a if a is None else a)
    if not a > 0 or not np.isfinite(a):
        raise HyojoError("sigmoid coefficient a must be a positive number, got %r" % a)
    if a < LINEAR_BELOW_A:
        return t
    lo, hi = 1 / (1 + np.exp(a / 2)), 1 / (1 + np.exp(-a / 2))
    out = (1 / (1 + np.exp(-a * (t - 0.5))) - lo) / (hi - lo)
    out[t == 0.0] = 0.0
    out[t == 1.0] = 1.0
    return out
