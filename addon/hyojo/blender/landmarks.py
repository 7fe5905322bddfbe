"""Landmarks in the scene: empties parented to a mesh, named 'hyojo_lm:NAME' or carrying the
property 'hyojo_landmark' (the property wins: Blender renames a copy to 'hyojo_lm:NAME.001')."""
PREFIX = "hyojo_lm:"
PROPERTY = "hyojo_landmark"


def landmark_name(empty):
    """The landmark an object stands for, or None when it is not a landmark empty."""
    if empty.type != "EMPTY":
        return None
    if PROPERTY in empty:
        return str(empty[PROPERTY])
    if empty.name.startswith(PREFIX):
        return empty.name.split(":", 1)[1].split(".")[0]
    return None


def landmarks_from_empties(obj):
    """{name: xyz} of the landmark empties parented to `obj`, in obj's coordinates."""
    points = {}
    inverse = obj.matrix_world.inverted()
    for child in obj.children:
        name = landmark_name(child)
        if name:
            points[name] = list(inverse @ child.matrix_world.translation)
    return points


def add_landmark_empty(obj, name, location, size, collections):
    """A sphere empty for landmark `name` at `location` (obj's coordinates), parented to obj."""
    import bpy
    empty = bpy.data.objects.new(PREFIX + name, None)
    empty[PROPERTY] = name
    empty.empty_display_type = "SPHERE"
    empty.empty_display_size = size
    empty.parent = obj
    empty.location = tuple(float(x) for x in location)
    for collection in collections:
        collection.objects.link(empty)
    return empty


# Where Auto Place found the face's mirror plane (a point and the normal, obj's coordinates) and
# the warning its fit gave; both kept on the mesh object, so mirroring works after reopening.
SYMMETRY_PROPERTY = "hyojo_symmetry"
WARNING_PROPERTY = "hyojo_landmark_warning"
# Each empty's last known place, so that a move is told from the twin's own update.
PLACED_AT = "hyojo_placed_at"


def landmark_empties(obj):
    """{name: empty} of the landmark empties parented to `obj`."""
    return {name: child for child in obj.children for name in [landmark_name(child)] if name}


def set_landmarks(obj, points, size, collections):
    """Moves (or adds) one landmark empty per {name: xyz} (obj's coordinates) and remembers where."""
    empties = landmark_empties(obj)
    for name, location in points.items():
        empty = empties.get(name) or add_landmark_empty(obj, name, location, size, collections)
        empty.matrix_world.translation = obj.matrix_world @ _vector(location)
        remember_place(empty)


def remember_place(empty):
    empty[PLACED_AT] = list(empty.matrix_world.translation)


def moved_since_placed(empty):
    placed = empty.get(PLACED_AT)
    return placed is None or (empty.matrix_world.translation - _vector(placed)).length > 1e-6 * max(
        1.0, empty.matrix_world.translation.length)


def store_symmetry(obj, centre, normal):
    obj[SYMMETRY_PROPERTY] = [float(x) for x in centre] + [float(x) for x in normal]


def mirrored(obj, location):
    """`location` (world) mirrored across obj's stored face plane, or None without one."""
    return _across_plane(obj, location, 2.0)


def on_mirror_plane(obj, location):
    """`location` (world) moved straight onto obj's stored face plane, or None without one."""
    return _across_plane(obj, location, 1.0)


def _across_plane(obj, location, times):
    """`location` moved `times` its distance from obj's stored face plane toward (and past) it."""
    plane = obj.get(SYMMETRY_PROPERTY)
    if plane is None:
        return None
    local = obj.matrix_world.inverted() @ location
    centre, normal = _vector(plane[:3]), _vector(plane[3:]).normalized()
    return obj.matrix_world @ (local - times * (local - centre).dot(normal) * normal)


def _vector(values):
    from mathutils import Vector
    return Vector([float(x) for x in values])
