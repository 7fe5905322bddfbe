"""The registration's default: the face pack's skin as the template, its first PRIOR_MODES identity
modes as the shape prior and its expression shapes as the blendshapes fitted while tracking, which
is the best setting docs/registration.md measured, so a user gets it without naming any file."""
import numpy as np

from ..face_pack import load_face_pack
from ..meshio import Mesh

# The prior's measured setting (docs/registration.md): more modes fit scan noise, fewer miss people.
PRIOR_MODES = 30
# Said instead of a file to register without a prior or blendshapes.
NONE = "none"


def pack_template(pack=None):
    """(template Mesh, (landmark names, points, units)) of the pack's generic skin."""
    pack = pack or load_face_pack()
    offsets, indices = pack.skin_faces()
    mesh = Mesh(np.ascontiguousarray(pack.vertices[:pack.skin_vertex_count]), offsets, indices)
    landmarks = pack.landmarks(pack.vertices)
    names = list(landmarks)
    return mesh, (names, np.array([landmarks[n] for n in names], np.float32), pack.units)


def chosen(value, default):
    """A prior or blendshape setting: None gives the default, "none" (any case) gives none."""
    if value is None:
        return default
    if isinstance(value, str) and value.strip().lower() == NONE:
        return None
    return value


def registration_template(root, template=None, template_landmarks=None):
    """(template, its landmarks) paths to register a raw-scan database with, or (None, None) for the
    face pack: a template given wins; one the database's manifest names is used unless it is in
    the pack's topology (then the pack, which brings the prior and blendshapes, serves better)."""
    if template:
        return template, template_landmarks
    from ..meshio import read_mesh
    from ..model.database import scan_template
    named, named_landmarks = scan_template(root)
    if named and named_landmarks and read_mesh(named).vertex_count != load_face_pack().skin_vertex_count:
        return named, named_landmarks
    return None, None
