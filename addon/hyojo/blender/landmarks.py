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
