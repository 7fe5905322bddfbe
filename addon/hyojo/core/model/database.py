"""Face databases: subjects x expressions in one topology, loaded into numpy for model building.

Two layouts are read:
  * a folder with manifest.json as written by make_face_db.py (``subjects[].files``), and
  * a plain folder of ``SUBJECT_EXPRESSION.obj|ply`` files, or ``SUBJECT/EXPRESSION.obj|ply``.
"""
import json
import os
import re
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

from ... import native
from ..errors import HyojoError, native_call
from ..expressions import ALL_EXPRESSIONS, LEARNT_EXPRESSIONS
from ..meshio import Mesh, read_mesh

MESH_EXTENSIONS = (".obj", ".ply", ".xyz")  # .xyz: a point cloud (raw scans only)


@dataclass
class Database:
    root: str
    subjects: List[str]
    neutrals: np.ndarray          # (S, V, 3) float32
    expressions: np.ndarray       # (n, V, 3) float32
    subject_of: np.ndarray        # (n,) row of neutrals
    expression_of: np.ndarray     # (n,) index into LEARNT_EXPRESSIONS
    topology: Mesh                # faces shared by every mesh (from the template or first neutral)
    landmarks: Optional[Dict[str, List[float]]] = None  # template landmarks, when the database has them
    units: str = "cm"
    missing: Dict[str, List[str]] = field(default_factory=dict)  # subject -> expressions it lacks

    @property
    def vertex_count(self):
        return self.neutrals.shape[1]

    def without(self, subjects):
        """The same database less some subjects (e.g. to hold them out for testing)."""
        drop = set(subjects)
        keep = [k for k, s in enumerate(self.subjects) if s not in drop]
        rows = np.isin(self.subject_of, keep)
        renumber = {old: new for new, old in enumerate(keep)}
        return Database(self.root, [self.subjects[k] for k in keep], self.neutrals[keep], self.expressions[rows],
                        np.array([renumber[s] for s in self.subject_of[rows]], np.int32), self.expression_of[rows],
                        self.topology, self.landmarks, self.units,
                        {s: m for s, m in self.missing.items() if s not in drop})

    def expression_mesh(self, subject, expression):
        """Vertices (V, 3) of one subject's expression, or None when it is missing."""
        s = self.subjects.index(subject)
        if expression == "neutral":
            return self.neutrals[s]
        e = LEARNT_EXPRESSIONS.index(expression)
        rows = np.nonzero((self.subject_of == s) & (self.expression_of == e))[0]
        return self.expressions[rows[0]] if len(rows) else None

    def summary(self):
        lines = ["%d subjects, %d expression meshes, %d vertices (%s)"
                 % (len(self.subjects), len(self.expressions), self.vertex_count, self.units)]
        for subject, names in sorted(self.missing.items()):
            lines.append("subject %s lacks %s (skipped)" % (subject, ", ".join(names)))
        return "\n".join(lines)


def read_landmarks_json(path):
    """A landmarks file (JSON {"units": .., "points": {name: [x, y, z]}}, MeshLab .pp or name,x,y,z CSV)
    -> (points dict, the units it declares or None). Parsed natively (_native.read_landmarks)."""
    data = native_call(native.load().read_landmarks, os.fspath(path))
    points = {name: [float(c) for c in p] for name, p in zip(data["names"], data["points"])}
    return points, data["units"] if data["units_declared"] else None


def write_landmarks_json(path, points, units=None):
    """Write {"units": .., "points": {name: [x, y, z]}} atomically (the make_face_db.py format)."""
    from ..atomic import write_text_atomically
    data = {"units": units or "cm", "points": {n: [round(float(c), 6) for c in p] for n, p in points.items()}}
    write_text_atomically(path, json.dumps(data, indent=1) + "\n")


def landmarks_file_for(mesh_path):
    """FILE.landmarks.json beside FILE.obj|ply|xyz, or None."""
    candidate = os.path.splitext(mesh_path)[0] + ".landmarks.json"
    return candidate if os.path.exists(candidate) else None


def _read_manifest(path):
    try:
        with open(path, encoding="utf-8") as f:
            manifest = json.load(f)
        manifest["subjects"]  # raises KeyError or TypeError when this is no database manifest
        return manifest
    except (OSError, ValueError, KeyError, TypeError, RecursionError) as error:
        raise HyojoError("%s: not a readable database manifest (%s)" % (path, error or type(error).__name__)) from None


def _template_paths(root, manifest):
    template = manifest.get("template") or {}
    if not isinstance(template, dict) or not all(isinstance(template.get(k), (str, type(None)))
                                                 for k in ("mesh", "landmarks")):
        raise HyojoError("%s: manifest field 'template' must be an object with mesh and landmarks paths"
                         % os.path.join(root, "manifest.json"))
    return tuple(os.path.join(root, template[k]) if template.get(k) else None for k in ("mesh", "landmarks"))


def is_scan_database(root):
    """Whether the folder's manifest says it holds raw scans (they need registering first)."""
    path = os.path.join(os.fspath(root), "manifest.json")
    return os.path.exists(path) and _read_manifest(path).get("kind") == "scan"


def scan_template(root):
    """(template mesh, its landmarks) that a raw-scan database's manifest names, else (None, None)."""
    path = os.path.join(os.fspath(root), "manifest.json")
    if not os.path.exists(path):
        return None, None
    manifest = _read_manifest(path)
    return _template_paths(os.fspath(root), manifest) if manifest.get("kind") == "scan" else (None, None)


def _files_from_manifest(root, allow_scans=False):
    path = os.path.join(root, "manifest.json")
    manifest = _read_manifest(path)
    if not isinstance(manifest, dict) or not isinstance(manifest.get("subjects"), list):
        raise HyojoError("%s: manifest field 'subjects' must be a list of subjects" % path)
    entries = manifest["subjects"]
    if manifest.get("kind") == "scan" and not allow_scans:
        raise HyojoError("%s: this database holds raw scans; register them onto a template first "
                         "(bin/hyojo build-model --db DIR registers them onto the face pack)" % path)
    files, order = {}, []
    for k, entry in enumerate(entries):
        subject = str(entry.get("id", "")) if isinstance(entry, dict) else ""
        if not subject:
            raise HyojoError("%s: subject entry %d has no id" % (path, k))
        if subject in order:
            raise HyojoError("%s: subject id %r appears twice" % (path, subject))
        order.append(subject)
        entry_files = entry.get("files", {})
        if not isinstance(entry_files, dict) or not all(isinstance(rel, str) and rel for rel in entry_files.values()):
            raise HyojoError("%s: subject %s: field 'files' must be an object of expression: path" % (path, subject))
        for expression, rel in entry_files.items():
            if expression not in ALL_EXPRESSIONS:
                raise HyojoError("%s: subject %s has unknown expression %r (known: %s)"
                                 % (path, subject, expression, ", ".join(ALL_EXPRESSIONS)))
            files[(subject, expression)] = os.path.join(root, rel)
    template_mesh, template_landmarks = _template_paths(root, manifest)
    return order, files, template_mesh, template_landmarks, manifest.get("units", "cm")


_EXPRESSION_SUFFIX = re.compile(r"^(?P<subject>.+?)_(?P<expression>%s)$"
                                % "|".join(sorted(ALL_EXPRESSIONS, key=len, reverse=True)))


def _files_from_folder(root):
    files, order = {}, []

    def add(subject, expression, path):
        if (subject, expression) in files:
            raise HyojoError("%s: subject %s has expression %r twice (also %s)"
                             % (path, subject, expression, files[(subject, expression)]))
        if subject not in order:
            order.append(subject)
        files[(subject, expression)] = path

    for name in sorted(os.listdir(root)):
        path = os.path.join(root, name)
        stem, ext = os.path.splitext(name)
        if os.path.isdir(path):
            for inner in sorted(os.listdir(path)):
                istem, iext = os.path.splitext(inner)
                if iext.lower() in MESH_EXTENSIONS:
                    if istem not in ALL_EXPRESSIONS:
                        raise HyojoError("%s: unknown expression %r (name files %s)"
                                         % (os.path.join(path, inner), istem, "|".join(ALL_EXPRESSIONS)))
                    add(name, istem, os.path.join(path, inner))
        elif ext.lower() in MESH_EXTENSIONS and stem != "template":
            match = _EXPRESSION_SUFFIX.match(stem)
            if not match:
                raise HyojoError("%s: file name is not SUBJECT_EXPRESSION with an expression among %s"
                                 % (path, ", ".join(ALL_EXPRESSIONS)))
            add(match["subject"], match["expression"], path)
    template = None
    for ext in MESH_EXTENSIONS:
        if os.path.exists(os.path.join(root, "template" + ext)):
            template = os.path.join(root, "template" + ext)
    landmarks = os.path.join(root, "template.landmarks.json")
    return order, files, template, landmarks if os.path.exists(landmarks) else None, None


def _database_files(root, allow_scans=False):
    """(subjects, files, template mesh, template landmarks, units) of a manifest or a plain folder."""
    if not os.path.isdir(root):
        raise HyojoError("%s: database folder not found" % root)
    if os.path.exists(os.path.join(root, "manifest.json")):
        return _files_from_manifest(root, allow_scans)
    return _files_from_folder(root)


def scan_database_folder(root):
    """What a database folder holds, without reading meshes: (subjects, {(subject, expression): path})."""
    return _database_files(os.fspath(root), allow_scans=True)[:2]


def load_database(root, progress=None, jobs=2):
    """Read every mesh of a database folder. Raises HyojoError naming the file or subject at fault."""
    root = os.fspath(root)
    order, files, template_mesh, template_landmarks, units = _database_files(root)
    if not files:
        raise HyojoError("%s: no meshes found (expected manifest.json or SUBJECT_EXPRESSION.obj|ply files)" % root)
    for subject in order:
        if (subject, "neutral") not in files:
            raise HyojoError("%s: subject %s has no neutral mesh; add one or remove the subject" % (root, subject))
    if len(order) < 2:
        raise HyojoError("%s: a model needs at least 2 subjects with a neutral, found %d" % (root, len(order)))

    keys = [(s, e) for s in order for e in ALL_EXPRESSIONS if (s, e) in files]
    meshes = {}
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:  # the native reader releases the GIL
        for k, (key, mesh) in enumerate(zip(keys, pool.map(lambda key: read_mesh(files[key]), keys))):
            meshes[key] = mesh
            if progress:
                progress((k + 1) / len(keys), "reading %s" % os.path.relpath(files[key], root))

    first_key = (order[0], "neutral")
    vertex_count = meshes[first_key].vertex_count
    for key in keys:
        if meshes[key].vertex_count != vertex_count:
            raise HyojoError("%s: %d vertices, but %s has %d; all meshes must share one topology "
                             "(register raw scans onto a template first)"
                             % (files[key], meshes[key].vertex_count, files[first_key], vertex_count))

    topology = meshes[first_key]
    if template_mesh and os.path.exists(template_mesh):
        template = read_mesh(template_mesh)
        if template.vertex_count == vertex_count:
            topology = template
    landmarks = read_landmarks_json(template_landmarks)[0] if template_landmarks else None

    vertices = {key: mesh.vertices for key, mesh in meshes.items()}
    return database_from_vertices(
        root, order, vertices, Mesh(topology.vertices, topology.face_offsets, topology.face_indices, topology.colors),
        landmarks=landmarks, units=units or "cm")


def database_from_vertices(root, subjects, vertices, topology, landmarks=None, units="cm"):
    """A Database from {(subject, expression): (V, 3) vertices} holding every subject's neutral;
    the expressions a subject lacks are listed in `missing`."""
    expression_keys = [(s, e) for s in subjects for e in LEARNT_EXPRESSIONS if (s, e) in vertices]
    missing = {s: [e for e in LEARNT_EXPRESSIONS if (s, e) not in vertices] for s in subjects}
    return Database(
        root=root,
        subjects=list(subjects),
        neutrals=np.stack([vertices[(s, "neutral")] for s in subjects]),
        expressions=np.stack([vertices[k] for k in expression_keys]),
        subject_of=np.array([subjects.index(s) for s, _ in expression_keys], np.int32),
        expression_of=np.array([LEARNT_EXPRESSIONS.index(e) for _, e in expression_keys], np.int32),
        topology=topology,
        landmarks=landmarks,
        units=units,
        missing={s: m for s, m in missing.items() if m},
    )
