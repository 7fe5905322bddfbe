"""The built-in face pack: ICT-FaceKit's morphable face (skin with eyes, teeth, gums and tongue as
their own surfaces, identity modes, expression shapes, landmarks) in one checked file, so that
Hyojo has real faces without anything outside itself.

The pack is made from ICT-FaceKit's model by `bin/make-face-pack` (which documents what is kept
and what that costs). Its layout (an .npz read without pickle):
  format, version                 "hyojo-face-pack", 1
  units                           "cm"; frame: x = the subject's left, y = up, z = forward
  vertices (V, 3) float32         the generic neutral: skin first (ICT's vertex order), then the parts
  face_offsets, face_indices      polygons of skin and parts (parts numbered after the skin)
  skin_vertex_count, skin_face_count
  region_names, region_starts, region_ends   vertex ranges, end exclusive (face, head_and_neck,
                                  mouth_socket, eye_socket_left ... iris_right)
  landmark_names (L,), landmark_vertices (L, 6) int32, landmark_weights (L, 6) float32
                                  each landmark a weighted mean of up to 6 vertices (-1: unused)
  identity_modes (K, V, 3) int16, identity_step      +1 standard deviation per mode, in steps of units
  expression_deltas (E, V, 3) int16, expression_step  one unit of weight per shape
  expression_names (E,)
  source, license                 provenance
  checksum                        SHA-256 of every other array, in key order
"""
import hashlib
import os
import zipfile
from dataclasses import dataclass

import numpy as np

from .errors import HyojoError

FORMAT = "hyojo-face-pack"
VERSION = 1
DEFAULT_PATH = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data", "face_pack.npz")
REBUILD_HINT = ("restore it from the add-on zip or a git checkout of Hyojo, or rebuild it with "
                "`bin/make-face-pack --corpus ICT_CORPUS_DIR` (ICT-FaceKit's model)")

_ARRAYS = ("format", "version", "units", "vertices", "face_offsets", "face_indices", "skin_vertex_count",
           "skin_face_count", "region_names", "region_starts", "region_ends", "landmark_names", "landmark_vertices",
           "landmark_weights", "identity_modes", "identity_step", "expression_deltas", "expression_step",
           "expression_names", "source", "license")


def checksum(arrays):
    """SHA-256 (hex) of the arrays' dtypes, shapes and bytes, in key order."""
    digest = hashlib.sha256()
    for key in sorted(k for k in arrays if k != "checksum"):
        a = np.ascontiguousarray(arrays[key])
        digest.update(("%s|%s|%s|" % (key, a.dtype.str, a.shape)).encode())
        digest.update(a.tobytes())
    return digest.hexdigest()


def write_face_pack(path, arrays):
    """Writes a pack (the arrays named in the module's header) atomically, with its checksum."""
    from .atomic import replacing
    missing = [k for k in _ARRAYS if k not in arrays]
    if missing:
        raise HyojoError("face pack: missing %s" % ", ".join(missing))
    arrays = dict(arrays, checksum=np.array(checksum(arrays)))
    with replacing(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez_compressed(f, **arrays)
            f.flush()
            os.fsync(f.fileno())


@dataclass(frozen=True)
class FacePack:
    path: str
    units: str
    vertices: np.ndarray            # (V, 3) float32, the generic neutral
    face_offsets: np.ndarray        # (F+1,) int32
    face_indices: np.ndarray        # int32
    skin_vertex_count: int
    skin_face_count: int
    regions: dict                   # name -> (first vertex, end vertex), end exclusive
    landmark_names: tuple
    landmark_vertices: np.ndarray   # (L, 6) int32, -1 where unused
    landmark_weights: np.ndarray    # (L, 6) float32
    identity_modes: np.ndarray      # (K, V, 3) float32, +1 sd each
    expression_deltas: np.ndarray   # (E, V, 3) float32
    expression_names: tuple
    source: str
    license: str

    @property
    def vertex_count(self):
        return len(self.vertices)

    @property
    def identity_mode_count(self):
        return len(self.identity_modes)

    def expression_index(self, name):
        try:
            return self.expression_names.index(name)
        except ValueError:
            raise HyojoError("%s: the face pack has no expression shape %r" % (self.path, name)) from None

    def face(self, identity=None, expressions=None):
        """Vertices (V, 3) float32 of a person: identity weights (up to K, in standard deviations)
        and expression weights (a dict name -> weight, or E values) on the generic neutral."""
        v = self.vertices.astype(np.float64)
        if identity is not None:
            w = np.asarray(identity, np.float64)
            if w.ndim != 1 or len(w) > self.identity_mode_count:
                raise HyojoError("the face pack has %d identity modes; %s weights given"
                                 % (self.identity_mode_count, w.shape))
            v += np.tensordot(w, self.identity_modes[:len(w)], 1)
        if expressions is not None:
            if isinstance(expressions, dict):
                b = np.zeros(len(self.expression_names))
                for name, weight in expressions.items():
                    b[self.expression_index(name)] = weight
            else:
                b = np.asarray(expressions, np.float64)
            nonzero = np.nonzero(b)[0]
            if len(nonzero):
                v += np.tensordot(b[nonzero], self.expression_deltas[nonzero], 1)
        return v.astype(np.float32)

    def landmarks(self, vertices):
        """Landmark positions {name: [x, y, z]} on a face in the pack's topology."""
        vertices = np.asarray(vertices, np.float64)
        index = np.maximum(self.landmark_vertices, 0)
        points = (vertices[index] * self.landmark_weights[..., None]).sum(1)
        return {name: p.tolist() for name, p in zip(self.landmark_names, points)}

    def skin_faces(self):
        """(face_offsets, face_indices) of the skin alone (the registration template's polygons)."""
        offsets = self.face_offsets[:self.skin_face_count + 1]
        return offsets.copy(), self.face_indices[:offsets[-1]].copy()

    def region_mask(self, *names):
        mask = np.zeros(self.vertex_count, bool)
        for name in names:
            first, end = self.regions[name]
            mask[first:end] = True
        return mask


_CACHE = {}


def load_face_pack(path=None):
    """The pack at `path` (default: the add-on's own), checked: a missing, damaged, altered or
    other-version file is one HyojoError naming the file and how to get it back. Cached per file."""
    path = os.path.abspath(os.fspath(path or DEFAULT_PATH))
    try:
        stat = os.stat(path)
    except OSError:
        raise HyojoError("%s: the face pack is missing; %s" % (path, REBUILD_HINT)) from None
    key = (path, stat.st_size, stat.st_mtime_ns)
    if key not in _CACHE:
        _CACHE.clear()
        _CACHE[key] = _read(path)
    return _CACHE[key]


def check_face_pack(path=None):
    """The quick part of load_face_pack's checks (present, a whole archive, this format and version;
    not the checksum), cheap enough for the add-on's start. Returns the path."""
    path = os.path.abspath(os.fspath(path or DEFAULT_PATH))
    if not os.path.exists(path):
        raise HyojoError("%s: the face pack is missing; %s" % (path, REBUILD_HINT))
    if not zipfile.is_zipfile(path):
        raise _damaged(path, "not a complete .npz archive; truncated?")
    try:
        with np.load(path, allow_pickle=False) as data:
            header = {k: data[k] for k in ("format", "version") if k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
        raise _damaged(path, str(error)) from None
    _check_header(path, header)
    return path


def _check_header(path, arrays):
    if str(arrays.get("format", "")) != FORMAT:
        raise _damaged(path, "not a Hyojo face pack")
    if int(arrays.get("version", -1)) != VERSION:
        raise HyojoError("%s: face pack version %s, this Hyojo reads version %d; %s"
                         % (path, arrays.get("version"), VERSION, REBUILD_HINT))


def _damaged(path, why):
    return HyojoError("%s: the face pack is damaged (%s); %s" % (path, why, REBUILD_HINT))


def _read(path):
    if not zipfile.is_zipfile(path):
        raise _damaged(path, "not a complete .npz archive; truncated?")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
        raise _damaged(path, str(error)) from None
    _check_header(path, arrays)
    missing = [k for k in _ARRAYS + ("checksum",) if k not in arrays]
    if missing:
        raise _damaged(path, "no %s" % ", ".join(missing))
    if str(arrays["checksum"]) != checksum(arrays):
        raise _damaged(path, "its checksum does not match its contents")
    return _build(path, arrays)


def _build(path, a):
    vertices = np.ascontiguousarray(a["vertices"], np.float32)
    count = len(vertices)
    offsets, indices = a["face_offsets"].astype(np.int32), a["face_indices"].astype(np.int32)
    modes, deltas = a["identity_modes"], a["expression_deltas"]
    skin_v, skin_f = int(a["skin_vertex_count"]), int(a["skin_face_count"])
    checks = [
        (vertices.ndim == 2 and vertices.shape[1] == 3, "vertices must be (V, 3)"),
        (offsets.ndim == 1 and len(offsets) >= 2 and offsets[0] == 0 and offsets[-1] == len(indices)
         and (np.diff(offsets) >= 3).all(), "face offsets out of order"),
        (len(indices) == 0 or (indices.min() >= 0 and indices.max() < count), "a face index out of range"),
        (0 < skin_v <= count and 0 < skin_f < len(offsets), "skin counts out of range"),
        (modes.ndim == 3 and modes.shape[1:] == vertices.shape, "identity_modes must be (K, V, 3)"),
        (deltas.ndim == 3 and deltas.shape[1:] == vertices.shape, "expression_deltas must be (E, V, 3)"),
        (len(a["expression_names"]) == len(deltas), "one expression name per shape"),
        (a["landmark_vertices"].shape == a["landmark_weights"].shape == (len(a["landmark_names"]), 6),
         "landmarks must be (L, 6)"),
        (a["landmark_vertices"].max() < count, "a landmark vertex out of range"),
        (np.isfinite(vertices).all(), "vertices not finite"),
    ]
    for ok, why in checks:
        if not ok:
            raise _damaged(path, why)
    regions = {str(n): (int(s), int(e)) for n, s, e in zip(a["region_names"], a["region_starts"], a["region_ends"])}
    return FacePack(
        path=path, units=str(a["units"]), vertices=vertices, face_offsets=offsets, face_indices=indices,
        skin_vertex_count=skin_v, skin_face_count=skin_f, regions=regions,
        landmark_names=tuple(str(n) for n in a["landmark_names"]),
        landmark_vertices=a["landmark_vertices"].astype(np.int32),
        landmark_weights=a["landmark_weights"].astype(np.float32),
        identity_modes=modes.astype(np.float32) * np.float32(a["identity_step"]),
        expression_deltas=deltas.astype(np.float32) * np.float32(a["expression_step"]),
        expression_names=tuple(str(n) for n in a["expression_names"]),
        source=str(a["source"]), license=str(a["license"]))
