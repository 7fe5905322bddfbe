"""Eyes, teeth, gums and tongue as one object, a child of a face in the face pack's skin topology.

Placed by core.fit.face_parts; it gets one shape key per Hyojo expression key of the face (the
parts' motion for that key's displacement: the lower teeth and tongue follow the jaw), each driven
by the face key's value through a plain driver (no Python expression, so a saved .blend plays and
renders without the add-on and without 'Auto Run Python Scripts'). A mesh of another topology gets
no parts: the caller says so."""
import bpy
import numpy as np

from ..core.face_pack import load_face_pack
from ..core.fit.face_parts import fit_parts, parts_displacement, parts_displacement_in_frame
from . import mesh_arrays, shape_keys
from .materials import PARTS, part_materials

SUFFIX = " eyes and teeth"
OWNER = "hyojo_parts_of"          # on the parts object: the face it belongs to
FRAME = "hyojo_parts_frame"       # on it too: scale and rotation of the pack in the face (refresh without a refit)
COLOUR = "Hyojo parts colour"     # per-vertex colour attribute (the iris's pupil and ring)
# Which material slot (PARTS' order) each region of the pack's parts takes.
REGION_MATERIAL = {
    "eye_socket_left": "Hyojo eye socket", "eye_socket_right": "Hyojo eye socket",
    "sclera_left": "Hyojo sclera", "sclera_right": "Hyojo sclera",
    "iris_left": "Hyojo iris", "iris_right": "Hyojo iris",
    "teeth_upper": "Hyojo teeth", "teeth_lower": "Hyojo teeth",
    "gums_and_tongue": "Hyojo gums and tongue",
}
# ICT's eye is two shells about one centre: the inner ball ("iris": its front cap, concave, is the
# iris around the pupil) and the outer ball ("sclera", whose front bulges into the cornea over the
# iris). Seen from the centre along the eye's axis, the iris spans this many degrees, the pupil
# this many, and the cornea's bulge this many (measured on the pack's generic neutral: the outer
# ball's radius is least at 30-40 degrees, the inner ball's front is concave out to 26).
IRIS_DEGREES, PUPIL_DEGREES, CORNEA_DEGREES = 26.0, 9.0, 28.0
LIMBUS_DEGREES = 21.0  # the iris darkens from here to its rim
PUPIL_COLOUR = (0.01, 0.01, 0.01)
IRIS_INNER, IRIS_OUTER, LIMBUS_COLOUR = (0.42, 0.25, 0.10), (0.22, 0.11, 0.05), (0.06, 0.035, 0.02)
WHITE_OF_EYE = (0.80, 0.77, 0.72)


def has_pack_topology(obj, pack=None):
    pack = pack or load_face_pack()
    return obj is not None and obj.type == "MESH" and len(obj.data.vertices) == pack.skin_vertex_count


def parts_of(face):
    """The parts object made for `face`, or None."""
    for child in face.children:
        if child.get(OWNER) == face.name and child.type == "MESH":
            return child
    return None


def _eye_angles(parts, side):
    """Degrees between the eye's axis (the face's forward) and each parts vertex, seen from the
    centre of that eye's inner ball."""
    first, end = parts.regions["iris_" + side]
    centre = parts.vertices[first:end].astype(np.float64).mean(0)
    axis = parts.rotation @ np.array([0.0, 0.0, 1.0])  # the pack's +z is forward
    d = parts.vertices.astype(np.float64) - centre
    cosine = (d @ axis) / np.maximum(np.linalg.norm(d, axis=1), 1e-12)
    return np.degrees(np.arccos(np.clip(cosine, -1, 1)))


def _colours(parts):
    """RGB per parts vertex; only the iris material reads it: pupil, iris (lighter near the pupil),
    a darker rim, the white of the eye under the sclera, and the dark inside seen through the pupil."""
    rgb = np.ones((len(parts.vertices), 3), np.float32)
    for side in ("left", "right"):
        first, end = parts.regions["iris_" + side]
        angle = _eye_angles(parts, side)[first:end, None]
        t = np.clip((angle - PUPIL_DEGREES) / (LIMBUS_DEGREES - PUPIL_DEGREES), 0, 1)
        iris = (1 - t) * np.array(IRIS_INNER) + t * np.array(IRIS_OUTER)
        rim = np.clip((angle - LIMBUS_DEGREES) / (IRIS_DEGREES - LIMBUS_DEGREES), 0, 1)
        iris = (1 - rim) * iris + rim * np.array(LIMBUS_COLOUR)
        # The pupil is a hole onto the ball's back half: both dark.
        dark = (angle < PUPIL_DEGREES) | (angle > 90)
        rgb[first:end] = np.where(dark, PUPIL_COLOUR, np.where(angle < IRIS_DEGREES, iris, WHITE_OF_EYE))
    return rgb


def _without_corneas(parts):
    """The parts' polygons less each outer ball's bulge over the iris (the cornea would hide it)."""
    offsets, indices = parts.face_offsets, parts.face_indices
    keep = np.ones(len(offsets) - 1, bool)
    first = indices[offsets[:-1]]
    for side in ("left", "right"):
        a, b = parts.regions["sclera_" + side]
        in_cornea = _eye_angles(parts, side) < CORNEA_DEGREES
        keep &= ~((first >= a) & (first < b) & in_cornea[first])
    counts = np.diff(offsets)
    new_offsets = np.concatenate([[0], np.cumsum(counts[keep])]).astype(np.int32)
    return new_offsets, indices[np.repeat(keep, counts)].astype(np.int32)


def _material_indices(parts, offsets, indices):
    first = indices[offsets[:-1]]
    slots = np.zeros(len(first), np.int32)
    names = list(PARTS)
    for region, (a, b) in parts.regions.items():
        slots[(first >= a) & (first < b)] = names.index(REGION_MATERIAL[region])
    return slots


def add_face_parts(face, pack=None):
    """The parts object of `face` (made, or its mesh replaced on a re-run), with one driven shape
    key per Hyojo expression key of the face. None when `face` is not in the pack's topology."""
    pack = pack or load_face_pack()
    if not has_pack_topology(face, pack):
        return None
    basis = shape_keys.basis_positions(face)
    parts = fit_parts(pack, basis)
    offsets, indices = _without_corneas(parts)
    name = face.name + SUFFIX
    mesh = mesh_arrays.new_mesh(name, parts.vertices, offsets, indices)
    colour = mesh.color_attributes.new(COLOUR, "FLOAT_COLOR", "POINT")
    rgba = np.ones((len(parts.vertices), 4), np.float32)
    rgba[:, :3] = _colours(parts)
    colour.data.foreach_set("color", rgba.ravel())
    for material in part_materials(max(face.dimensions), COLOUR).values():
        mesh.materials.append(material)
    mesh.polygons.foreach_set("material_index", _material_indices(parts, offsets, indices))
    obj = _parts_object(face, name, mesh)
    obj[FRAME] = [parts.scale] + [float(x) for x in parts.rotation.ravel()]
    _add_driven_keys(face, obj, pack, parts, basis)
    return obj


def refresh_part_keys(face, names, pack=None):
    """Rewrites the parts' keys `names` from the face's keys of the same names, after a strength
    change rewrote them (the live slider): the teeth keep following the jaw. No-op without parts."""
    obj = parts_of(face)
    if obj is None or FRAME not in obj or obj.data.shape_keys is None:
        return
    pack = pack or load_face_pack()
    frame = np.asarray(obj[FRAME], np.float64)
    scale, rotation = frame[0], frame[1:10].reshape(3, 3)
    basis = shape_keys.basis_positions(face)
    for name in names:
        if name in obj.data.shape_keys.key_blocks:
            delta = shape_keys.key_positions(face, name) - basis
            shape_keys.set_key_offset(obj, name, parts_displacement_in_frame(pack, scale, rotation, delta))


def _parts_object(face, name, mesh):
    obj = parts_of(face)
    if obj is None:
        obj = bpy.data.objects.new(name, mesh)
        for collection in face.users_collection:
            collection.objects.link(obj)
        obj[OWNER] = face.name
        obj.parent = face
    else:
        old = obj.data
        obj.data = mesh
        if old.users == 0:
            bpy.data.meshes.remove(old)
        obj.name = name
    obj.matrix_parent_inverse.identity()  # the parts are in the face's own coordinates
    obj.location, obj.rotation_euler, obj.scale = (0, 0, 0), (0, 0, 0), (1, 1, 1)
    return obj


def _add_driven_keys(face, obj, pack, parts, basis):
    names = shape_keys.hyojo_key_names(face)
    if not names:
        return
    face_keys = face.data.shape_keys
    displacements = {}
    for name in names:
        delta = shape_keys.key_positions(face, name) - basis
        displacements[name] = parts_displacement(pack, parts, delta)
    shape_keys.write_keys(obj, displacements)
    for name in names:
        block = obj.data.shape_keys.key_blocks[name]
        source = face_keys.key_blocks[name]
        block.slider_min, block.slider_max = source.slider_min, source.slider_max
        driver = block.driver_add("value").driver
        driver.type = "AVERAGE"  # one variable: its value, no Python expression
        variable = driver.variables.new()
        variable.name = "key"
        variable.type = "SINGLE_PROP"
        target = variable.targets[0]
        target.id_type = "KEY"
        target.id = face_keys
        target.data_path = 'key_blocks["%s"].value' % name.replace('"', '\\"')
