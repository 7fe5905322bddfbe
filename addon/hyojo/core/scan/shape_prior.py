"""Priors for registration from a morphable model in the template's topology: identity modes
(ShapePrior, fitted to a neutral) and expression blendshapes (Blendshapes, fitted while tracking).

A prior file is an .npz (read without pickle) holding the mean shape and the modes, one row per
template vertex in the template's vertex order, with weights of unit variance:
  neutral (or mean)          (V, 3)
  identity_modes (or modes)  (K, V, 3) or (K, 3V)
  sd (optional)              (K,) standard deviation of each mode's weight, when the modes are unit vectors
  units (optional)           "cm" or "mm"; default: the template's
This is the layout of ICT-FaceKit's model as the shared corpus stores it (ict_face_model.npz).
Hyojo's face pack (core/face_pack.py) is read as both: its skin's (or, for a template with the
parts, all its) identity modes and expression shapes.

A blendshape file is an .npz of the template's expression deltas from its neutral:
  expression_deltas (or blendshapes)  (K, V, 3) or (K, 3V), one unit of weight each
  expression_names (optional)         (K,) names, reported back with the fitted weights
  units (optional)                    "cm" or "mm"; default: the template's
ICT-FaceKit's 53 ARKit-like shapes are stored so in the same file.
"""
import os
import zipfile
from dataclasses import dataclass

import numpy as np

from ..errors import HyojoError
from ..face_pack import FORMAT as FACE_PACK_FORMAT, load_face_pack
from .units import MM_PER_UNIT


@dataclass(frozen=True)
class ShapePrior:
    path: str
    mean: np.ndarray    # (V, 3) float32, template units
    modes: np.ndarray   # (K, V, 3) float32, C-contiguous, template units per unit weight
    # How tightly the weights are held to their unit spread against the scan (1: as the model says).
    weight: float = 1.0

    @property
    def mode_count(self):
        return self.modes.shape[0]

    def native_options(self):
        """register_scan keyword arguments."""
        return {"shape_prior_mean": self.mean, "shape_prior_modes": self.modes, "shape_prior_weight": self.weight}


@dataclass(frozen=True)
class Blendshapes:
    path: str
    deltas: np.ndarray  # (K, V, 3) float32, C-contiguous, template units per unit weight
    names: tuple        # K names ("shape 0", ... when the file has none)

    def native_options(self):
        """register_scan keyword arguments (used while tracking)."""
        return {"expression_modes": self.deltas}


def _first(data, names, path, what):
    for name in names:
        if name in data.files:
            return data[name]
    raise HyojoError("%s: no %s array in the %s" % (path, " or ".join(repr(n) for n in names), what))


def _pack_rows(path, template_vertex_count):
    """The face pack at `path` and the vertex rows a template of that many vertices uses, or None
    when `path` is not a face pack."""
    if not zipfile.is_zipfile(path):
        return None
    with np.load(path, allow_pickle=False) as data:
        if "format" not in data.files or str(data["format"]) != FACE_PACK_FORMAT:
            return None
    pack = load_face_pack(path)
    if template_vertex_count not in (pack.skin_vertex_count, pack.vertex_count):
        raise HyojoError("%s: the face pack has %d skin vertices (%d with the eyes and mouth parts) but the template "
                         "has %d; use the pack's own template" % (path, pack.skin_vertex_count, pack.vertex_count,
                                                                  template_vertex_count))
    return pack, slice(0, template_vertex_count)


def _open_npz(path, what):
    path = os.fspath(path)
    if not os.path.exists(path):
        raise HyojoError("%s: %s file not found" % (path, what))
    if not zipfile.is_zipfile(path):
        raise HyojoError("%s: not a readable .npz %s (numpy's savez writes one)" % (path, what))
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError) as error:
        raise HyojoError("%s: not a readable .npz %s (%s)" % (path, what, error)) from None


def _unit_factor(path, units, template_units):
    """Factor from the file's units to the template's (1 when either is unknown)."""
    if not (units and template_units and units != template_units):
        return 1.0
    if units not in MM_PER_UNIT or template_units not in MM_PER_UNIT:
        raise HyojoError("%s: unknown units %r (cm or mm)" % (path, units))
    return MM_PER_UNIT[units] / MM_PER_UNIT[template_units]


def read_shape_prior(path, template_vertex_count, template_units="", modes=None, weight=None):
    """Reads a prior .npz for a template of `template_vertex_count` vertices in `template_units`,
    keeping its first `modes` modes (None: all), held to their spread with `weight` (None: 1).
    Errors name the file and the field."""
    path = os.fspath(path)
    weight = 1.0 if weight is None else float(weight)
    if not (np.isfinite(weight) and weight > 0):
        raise HyojoError("%s: the shape prior's weight must be a number above 0, not %r" % (path, weight))
    what = "shape prior (it needs the mean shape and the identity modes)"
    _open_npz(path, "shape prior").close()
    pack = _pack_rows(path, template_vertex_count)
    if pack:
        pack, rows = pack
        mean, all_modes, sd, units = pack.vertices[rows], pack.identity_modes[:, rows], None, pack.units
    else:
        with _open_npz(path, "shape prior") as data:
            mean = np.asarray(_first(data, ("neutral", "mean"), path, what), np.float64)
            all_modes = np.asarray(_first(data, ("identity_modes", "modes"), path, what), np.float64)
            sd = np.asarray(data["sd"], np.float64) if "sd" in data.files else None
            units = str(data["units"]) if "units" in data.files else ""
    if mean.ndim != 2 or mean.shape[1] != 3:
        raise HyojoError("%s: the mean shape must be (vertices, 3), not %s" % (path, mean.shape))
    if mean.shape[0] != template_vertex_count:
        raise HyojoError("%s: the shape prior has %d vertices but the template has %d; the prior must use the "
                         "template's topology (same vertices, same order)" % (path, mean.shape[0], template_vertex_count))
    if all_modes.ndim == 2 and all_modes.shape[1] == 3 * mean.shape[0]:
        all_modes = all_modes.reshape(all_modes.shape[0], mean.shape[0], 3)
    if all_modes.ndim != 3 or all_modes.shape[1:] != mean.shape:
        raise HyojoError("%s: the modes must be (modes, %d, 3), not %s" % (path, mean.shape[0], all_modes.shape))
    count = all_modes.shape[0] if modes is None else int(modes)
    if not 1 <= count <= all_modes.shape[0]:
        raise HyojoError("%s: asked for %d modes but the prior has %d" % (path, count, all_modes.shape[0]))
    chosen = all_modes[:count]
    if sd is not None:
        if sd.shape != (all_modes.shape[0],):
            raise HyojoError("%s: 'sd' must hold one value per mode (%d), not %s" % (path, all_modes.shape[0], sd.shape))
        chosen = chosen * sd[:count, None, None]
    if not (np.isfinite(mean).all() and np.isfinite(chosen).all()):
        raise HyojoError("%s: the shape prior holds NaN or infinite values" % path)
    factor = _unit_factor(path, units, template_units)
    mean, chosen = mean * factor, chosen * factor
    return ShapePrior(path=path, mean=np.ascontiguousarray(mean, np.float32),
                      modes=np.ascontiguousarray(chosen, np.float32), weight=weight)


def read_blendshapes(path, template_vertex_count, template_units=""):
    """Reads a blendshape .npz (expression deltas) for a template of `template_vertex_count`
    vertices in `template_units`. Errors name the file and the field."""
    path = os.fspath(path)
    _open_npz(path, "blendshape file").close()
    pack = _pack_rows(path, template_vertex_count)
    if pack:
        pack, rows = pack
        deltas, names, units = pack.expression_deltas[:, rows], list(pack.expression_names), pack.units
    else:
        with _open_npz(path, "blendshape file") as data:
            deltas = np.asarray(_first(data, ("expression_deltas", "blendshapes"), path,
                                       "blendshape file (it needs the expression deltas)"), np.float64)
            names = [str(n) for n in data["expression_names"]] if "expression_names" in data.files else None
            units = str(data["units"]) if "units" in data.files else ""
    if deltas.ndim == 2 and deltas.shape[1] == 3 * template_vertex_count:
        deltas = deltas.reshape(deltas.shape[0], template_vertex_count, 3)
    if deltas.ndim != 3 or deltas.shape[2] != 3 or deltas.shape[0] == 0:
        raise HyojoError("%s: the expression deltas must be (shapes, vertices, 3), not %s" % (path, deltas.shape))
    if deltas.shape[1] != template_vertex_count:
        raise HyojoError("%s: the blendshapes have %d vertices but the template has %d; they must use the "
                         "template's topology (same vertices, same order)" % (path, deltas.shape[1], template_vertex_count))
    if names is not None and len(names) != deltas.shape[0]:
        raise HyojoError("%s: 'expression_names' has %d names for %d blendshapes" % (path, len(names), deltas.shape[0]))
    if not np.isfinite(deltas).all():
        raise HyojoError("%s: the blendshapes hold NaN or infinite values" % path)
    deltas = deltas * _unit_factor(path, units, template_units)
    return Blendshapes(path=path, deltas=np.ascontiguousarray(deltas, np.float32),
                       names=tuple(names or ("shape %d" % k for k in range(deltas.shape[0]))))
