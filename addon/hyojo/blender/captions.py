"""Captions in the render: the current word and mora as text objects in front of the camera, on a
dark band at the bottom of the frame, each shown only on its frames by keyed visibility (no frame
handler, so a saved .blend renders them without the add-on). Japanese needs a font with kana and
kanji: the first CJK font found on the system, packed into the .blend."""
import os

import bpy

from ..core.errors import HyojoError
from ..core.speech.captions import captions

COLLECTION = "Hyojo captions"
TAG = "hyojo_caption"
# Debian's Japanese fonts, most legible first (fonts-ipafont-gothic is in bin/install-deps).
FONT_PATHS = (
    "/usr/share/fonts/opentype/ipafont-gothic/ipagp.ttf",
    "/usr/share/fonts/opentype/ipafont-gothic/ipag.ttf",
    "/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc",
    "/usr/share/fonts/truetype/fonts-japanese-gothic.ttf",
    "/usr/share/fonts/truetype/vlgothic/VL-PGothic-Regular.ttf",
)
# Sizes and places as shares of the frame's height (x: of its width), from its centre: the word
# and, larger, the mora on one line, on a dark band under the chin (the camera preset leaves about
# a fifth of the frame below the chin).
MORA_SIZE, WORD_SIZE = 0.085, 0.065
BASELINE = -0.465
WORD_X, MORA_X = -0.02, 0.03        # the word ends left of the centre, the mora starts right of it
BAND_TOP = -0.36
# The captions stand this share of the way from the camera to the face: in front of it, and far
# beyond the camera's near clipping distance.
DEPTH_SHARE = 0.25


def caption_font():
    for path in FONT_PATHS:
        if os.path.exists(path):
            font = bpy.data.fonts.load(path, check_existing=True)
            if font.packed_file is None:
                font.pack()  # the .blend renders its captions on a machine without the font
            return font
    raise HyojoError("captions need a Japanese font; install the Debian package fonts-ipafont-gothic "
                     "(or fonts-noto-cjk)")


def _frame_height(scene, camera, depth):
    """The height of the camera's view at `depth` in front of it (world units)."""
    data = camera.data
    width, height = scene.render.resolution_x, scene.render.resolution_y
    sensor = data.sensor_height if data.sensor_fit == "VERTICAL" else data.sensor_width
    larger = depth * sensor / data.lens
    if data.sensor_fit == "VERTICAL" or (data.sensor_fit == "AUTO" and height > width):
        return larger
    return larger * height / width


def _emission(name, colour):
    material = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Color"].default_value = colour
    output = nodes.new("ShaderNodeOutputMaterial")
    material.node_tree.links.new(emission.outputs["Emission"], output.inputs["Surface"])
    material.diffuse_color = colour
    if hasattr(material, "shadow_method"):  # EEVEE up to 4.1; later ones read the object's visible_shadow
        material.shadow_method = "NONE"
    return material


def remove_captions(scene):
    collection = bpy.data.collections.get(COLLECTION)
    if collection is None:
        return
    for obj in list(collection.objects):
        data = obj.data
        bpy.data.objects.remove(obj)
        if data is not None and data.users == 0:
            (bpy.data.curves if isinstance(data, bpy.types.Curve) else bpy.data.meshes).remove(data)
    if collection.name in scene.collection.children:
        scene.collection.children.unlink(collection)
    bpy.data.collections.remove(collection)


def _place(obj, camera, depth, x, y, collection):
    obj.parent = camera
    obj.matrix_parent_inverse.identity()
    obj.location = (x, y, -depth)
    obj.rotation_euler = (0, 0, 0)
    if hasattr(obj, "visible_shadow"):
        obj.visible_shadow = False
    obj[TAG] = True
    collection.objects.link(obj)


def _key_visibility(obj, first, last):
    """Hidden before `first` and after `last`, shown between: keyed, constant between keys."""
    for frame, hidden in ((first - 1, True), (first, False), (last + 1, True)):
        obj.hide_render = obj.hide_viewport = hidden
        obj.keyframe_insert("hide_render", frame=frame)
        obj.keyframe_insert("hide_viewport", frame=frame)
    for curve in obj.animation_data.action.fcurves:
        for point in curve.keyframe_points:
            point.interpolation = "CONSTANT"


def add_captions(scene, camera, results, face):
    """Text objects for the words and morae of `results` (hyojo.api animate_* results) in front
    of `camera`, between it and `face`; replaces earlier captions. Returns them."""
    from mathutils import Vector
    remove_captions(scene)
    font = caption_font()
    bpy.context.view_layer.update()
    centre = face.matrix_world @ (sum((Vector(c) for c in face.bound_box), Vector()) / 8)
    distance = (camera.matrix_world.translation - centre).length
    collection = bpy.data.collections.new(COLLECTION)
    scene.collection.children.link(collection)
    depth = DEPTH_SHARE * distance
    height = _frame_height(scene, camera, depth)
    aspect = scene.render.resolution_x / scene.render.resolution_y
    white, dark = _emission("Hyojo caption", (1, 1, 1, 1)), _emission("Hyojo caption band", (0, 0, 0, 1))
    band_mesh = bpy.data.meshes.new("Hyojo caption band")
    half_width, bottom = 0.5 * height * aspect * 1.02, -0.51 * height
    band_mesh.from_pydata([(-half_width, bottom, 0), (half_width, bottom, 0), (half_width, BAND_TOP * height, 0),
                           (-half_width, BAND_TOP * height, 0)], [], [(0, 1, 2, 3)])
    band_mesh.materials.append(dark)
    band = bpy.data.objects.new("Hyojo caption band", band_mesh)
    _place(band, camera, depth * 1.01, 0, 0, collection)  # just behind the text
    shown = []
    for caption in captions(results):
        mora = caption.kind == "mora"
        curve = bpy.data.curves.new("Hyojo %s %s" % (caption.kind, caption.text), "FONT")
        curve.body = caption.text
        curve.font = font
        curve.size = (MORA_SIZE if mora else WORD_SIZE) * height
        curve.align_x = "LEFT" if mora else "RIGHT"
        curve.materials.append(white)
        obj = bpy.data.objects.new(curve.name, curve)
        _place(obj, camera, depth, (MORA_X if mora else WORD_X) * height * aspect, BASELINE * height, collection)
        obj["hyojo_caption_frames"] = [caption.first, caption.last]
        _key_visibility(obj, caption.first, caption.last)
        shown.append(obj)
    return shown
