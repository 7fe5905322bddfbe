"""The materials of a rendered face: skin (scan colours where the mesh has them, subsurface
scattering scaled to the face), and the eyes, teeth, gums, tongue and eye sockets of its parts.

Principled BSDF's sockets were renamed in Blender 4.0 ("Subsurface" became "Subsurface Weight",
"Specular" "Specular IOR Level"; "Subsurface Color" went): each value is set on the first socket
name this Blender has, so one material reads the same from 3.4 to 5.x."""
import bpy

SKIN = "Hyojo skin"
SKIN_TONE = (0.62, 0.40, 0.30, 1.0)    # a light skin tone where the mesh has no colours
# Light in skin scatters about this share of the head's size (its largest dimension; red goes
# furthest): a few millimetres on a real head, enough to soften the shading, not so much that the
# face looks like wax.
SUBSURFACE_PER_HEAD_SIZE = 0.008
SUBSURFACE_RADIUS = (1.0, 0.35, 0.2)

# Each part: base colour, roughness, subsurface weight, and whether it reads the colour attribute
# (the iris: pupil and iris ring painted per vertex by blender.face_parts).
PARTS = {
    "Hyojo eye socket": ((0.015, 0.008, 0.007, 1.0), 0.9, 0.0, False),
    "Hyojo sclera": ((0.82, 0.78, 0.74, 1.0), 0.08, 0.2, False),
    "Hyojo iris": ((0.25, 0.13, 0.06, 1.0), 0.25, 0.0, True),
    "Hyojo teeth": ((0.80, 0.76, 0.66, 1.0), 0.45, 0.1, False),
    "Hyojo gums and tongue": ((0.55, 0.16, 0.16, 1.0), 0.35, 0.3, False),
}


def set_input(bsdf, names, value):
    """Sets the first of `names` that this Blender's Principled BSDF has; returns its name or None."""
    for name in names:
        socket = bsdf.inputs.get(name)
        if socket is not None:
            socket.default_value = value
            return name
    return None


def _principled(material):
    material.use_nodes = True
    return next(n for n in material.node_tree.nodes if n.type == "BSDF_PRINCIPLED")


def _subsurface(bsdf, weight, colour, radius_scale):
    set_input(bsdf, ("Subsurface Weight", "Subsurface"), weight)
    set_input(bsdf, ("Subsurface Color",), colour)  # 3.x mixes towards it; 4.x scatters the base colour
    if set_input(bsdf, ("Subsurface Scale",), radius_scale):
        set_input(bsdf, ("Subsurface Radius",), SUBSURFACE_RADIUS)
    else:
        set_input(bsdf, ("Subsurface Radius",), tuple(radius_scale * r for r in SUBSURFACE_RADIUS))


def _colour_from_attribute(material, bsdf, attribute_name):
    nodes, links = material.node_tree.nodes, material.node_tree.links
    attribute = nodes.get("Hyojo colour") or nodes.new("ShaderNodeAttribute")
    attribute.name = "Hyojo colour"
    attribute.attribute_name = attribute_name
    links.new(attribute.outputs["Color"], bsdf.inputs["Base Color"])
    for name in ("Subsurface Color",):
        if bsdf.inputs.get(name) is not None:
            links.new(attribute.outputs["Color"], bsdf.inputs[name])


def skin_material(obj, head_size):
    """The skin material on `obj` (its first slot when it has none): the mesh's first colour
    attribute as colour, else a skin tone; subsurface scattering over a depth scaled to
    `head_size` (the head's largest dimension in world units)."""
    material = bpy.data.materials.get(SKIN) or bpy.data.materials.new(SKIN)
    bsdf = _principled(material)
    bsdf.inputs["Roughness"].default_value = 0.5
    set_input(bsdf, ("Specular IOR Level", "Specular"), 0.4)
    _subsurface(bsdf, 0.25, SKIN_TONE, SUBSURFACE_PER_HEAD_SIZE * head_size)
    colors = obj.data.color_attributes
    if len(colors):
        _colour_from_attribute(material, bsdf, colors[0].name)
    else:
        bsdf.inputs["Base Color"].default_value = SKIN_TONE
    material.diffuse_color = SKIN_TONE  # what Workbench and the viewport show
    if not obj.data.materials:
        obj.data.materials.append(material)
    return material


def part_materials(head_size, colour_attribute):
    """{name: material} for the parts, in PARTS' order (material slots follow it)."""
    materials = {}
    for name, (colour, roughness, subsurface, from_attribute) in PARTS.items():
        material = bpy.data.materials.get(name) or bpy.data.materials.new(name)
        bsdf = _principled(material)
        bsdf.inputs["Base Color"].default_value = colour
        bsdf.inputs["Roughness"].default_value = roughness
        set_input(bsdf, ("Specular IOR Level", "Specular"), 0.5)
        _subsurface(bsdf, subsurface, colour, SUBSURFACE_PER_HEAD_SIZE * head_size * 0.5)
        if from_attribute:
            _colour_from_attribute(material, bsdf, colour_attribute)
        material.diffuse_color = colour
        materials[name] = material
    return materials
