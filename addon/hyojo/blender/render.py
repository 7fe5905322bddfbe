"""Render preset for clips: a camera framed on the face from its landmarks (front or three-quarter),
a three-point light rig, the skin material, EEVEE (or Cycles without the denoiser), MP4 (H.264,
AAC when the scene has sound) and a PNG contact sheet of key frames, both reporting progress."""
import contextlib
import math
import os
import shutil
import tempfile

import bpy
import numpy as np
from mathutils import Matrix, Vector

from ..core.atomic import replacing
from .compat import sequencer_strips, use_eevee
from .materials import skin_material

# Framing from the landmarks: the picture's centre lies this share of the way from the eyes to the
# chin (about the nose tip), and the picture is this many eye-to-chin distances high. A face is
# about 1.8 eye-to-chin distances from hairline to chin, so it fills about 75% of the frame's
# height, with room under the chin for captions.
CENTRE_TOWARDS_CHIN = 0.35
HEIGHT_PER_EYES_TO_CHIN = 2.3
THREE_QUARTER_PIVOT_DEPTH = 0.17  # the turn's pivot this share of the frame's height behind the centre
FRAME_MARGIN = 1.05    # the face's height fills the frame but for this much room
SHADOW_CLIP_START = 0.25  # of the light's distance to the face (see setup)
LIGHT_SIZE = 0.6       # area lights this share of the face's height: soft, but still modelling


def face_frame(obj, binding, landmarks=None):
    """World-space (centre, forward, up, height) of the face: directions from the face binding
    (model frame: +z forward, +y up), centre and size from the landmarks or the bounding box."""
    rotation = obj.matrix_world.to_3x3()
    frame = Matrix([list(r) for r in binding.frame]) if binding is not None else Matrix.Identity(3)
    forward = (rotation @ (frame @ Vector((0, 0, 1)))).normalized()
    up = (rotation @ (frame @ Vector((0, 1, 0)))).normalized()
    if landmarks and {"pupil_left", "pupil_right", "lm08"} <= set(landmarks):
        points = [obj.matrix_world @ Vector(landmarks[n]) for n in ("pupil_left", "pupil_right", "lm08")]
        eyes = (points[0] + points[1]) / 2
        centre = eyes + CENTRE_TOWARDS_CHIN * (points[2] - eyes)
        height = HEIGHT_PER_EYES_TO_CHIN * (eyes - points[2]).length
    else:
        corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
        centre = sum(corners, Vector()) / 8
        height = max((c - centre).dot(up) for c in corners) * 2
    return centre, forward, up, height


def _look_at(obj, target, up):
    """Point the object's -Z at `target` with its +Y along `up` (cameras and lights look down -Z)."""
    direction = (target - obj.location).normalized()
    y_axis = (up - direction * up.dot(direction)).normalized()
    z_axis = -direction
    x_axis = y_axis.cross(z_axis)
    obj.rotation_euler = Matrix((x_axis, y_axis, z_axis)).transposed().to_euler()




RIG_COLLECTION = "Hyojo rig"


def rig_collection(scene):
    """The collection holding Hyojo's camera and lights in `scene`: made once, then reused."""
    rig = bpy.data.collections.get(RIG_COLLECTION) or bpy.data.collections.new(RIG_COLLECTION)
    if rig.name not in scene.collection.children:
        scene.collection.children.link(rig)
    return rig


def _link_once(obj, rig):
    """`obj` in the rig collection only (an older setup linked it to the scene's own collection)."""
    if obj.name not in rig.objects:
        rig.objects.link(obj)
    for collection in list(obj.users_collection):
        if collection != rig:
            collection.objects.unlink(obj)


def setup(scene, obj, binding, landmarks=None, view="front", engine="EEVEE", resolution=(960, 720), fps=24,
          samples=16):
    """Camera, lights, material and render settings for `obj`; returns the camera object."""
    bpy.context.view_layer.update()  # matrix_world must reflect the object's current transform
    centre, forward, up, height = face_frame(obj, binding, landmarks)
    if view == "three_quarter":
        # Turn about a point inside the head, not on its nose: the face stays in the middle.
        centre = centre - forward * THREE_QUARTER_PIVOT_DEPTH * height
        forward = (Matrix.Rotation(math.radians(35), 3, up) @ forward).normalized()
    elif view != "front":
        raise ValueError("unknown view %r (use front or three_quarter)" % view)
    cam_data = bpy.data.cameras.get("Hyojo camera") or bpy.data.cameras.new("Hyojo camera")
    cam_data.lens = 85
    rig = rig_collection(scene)
    cam = bpy.data.objects.get("Hyojo camera") or bpy.data.objects.new("Hyojo camera", cam_data)
    _link_once(cam, rig)
    sensor_fit = cam_data.sensor_width
    distance = height * cam_data.lens / sensor_fit * max(1.0, resolution[0] / resolution[1]) * FRAME_MARGIN
    cam.location = centre + forward * distance
    _look_at(cam, centre, up)
    scene.camera = cam
    side = forward.cross(up).normalized()
    # (name, side, yaw, pitch, watts at 1 unit of distance): key, softer fill, rim from behind.
    lights = [("key", 1.0, 45, 35, 10.0), ("fill", -1.0, 40, 10, 3.5), ("rim", 0.3, 160, 50, 8.0)]
    for name, sign, yaw, pitch, power in lights:
        data = bpy.data.lights.get("Hyojo " + name) or bpy.data.lights.new("Hyojo " + name, "AREA")
        data.energy = power * distance ** 2  # same light on the face whatever the scene's scale
        data.size = height * LIGHT_SIZE
        if hasattr(data, "shadow_buffer_clip_start"):  # EEVEE Legacy's shadow maps (gone in 4.2's EEVEE)
            # Nothing is near the light: a clip start this far keeps the shadow map's depth precise
            # enough that the nose's shadow does not leak a bright wedge onto the cheek.
            data.shadow_buffer_clip_start = SHADOW_CLIP_START * distance
        light = bpy.data.objects.get("Hyojo " + name) or bpy.data.objects.new("Hyojo " + name, data)
        _link_once(light, rig)
        direction = (Matrix.Rotation(math.radians(sign * yaw), 3, up) @ forward)
        direction = (Matrix.Rotation(math.radians(pitch), 3, side) @ direction).normalized()
        light.location = centre + direction * distance
        _look_at(light, centre, up)
    skin_material(obj, max(obj.dimensions))
    world = scene.world or bpy.data.worlds.new("Hyojo world")
    scene.world = world
    world.color = (0.05, 0.05, 0.06)
    if engine == "CYCLES":
        scene.render.engine = "CYCLES"
        scene.cycles.samples = max(16, samples)
        scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    elif engine == "EEVEE":
        use_eevee(scene)
        scene.eevee.taa_render_samples = samples
    else:
        scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.fps = int(fps)
    scene.render.fps_base = 1.0
    return cam


def has_sound(scene):
    editor = scene.sequence_editor
    if editor is None:
        return False
    return any(s.type == "SOUND" for s in sequencer_strips(editor, nested=True))


class _FrameCounter:
    """Calls progress(0, total) as a render starts and progress(done, total) after each frame,
    through a render_post handler that is there only while one render runs."""

    def __init__(self, progress, total):
        self.progress, self.total, self.done = progress, total, 0

    def __call__(self, *_args):
        self.done += 1
        self.progress(self.done, self.total)

    def __enter__(self):
        if self.progress is not None:
            self.progress(0, self.total)  # the clock starts now, not after the first frame
            bpy.app.handlers.render_post.append(self)
        return self

    def __exit__(self, *_exc):
        if self in bpy.app.handlers.render_post:
            bpy.app.handlers.render_post.remove(self)


def render_movie(scene, path, frame_start, frame_end, progress=None, atomic=True):
    """MP4 (H.264; AAC audio when the scene has sound strips), written to a temporary name first
    (atomic=False: straight to `path`, a temporary name its caller chose); progress(0, frames)
    first, then progress(frames done, frames) after each frame."""
    path = os.path.abspath(path)
    scene.frame_start, scene.frame_end = int(frame_start), int(frame_end)
    settings = scene.render.image_settings
    settings.file_format = "FFMPEG"
    scene.render.ffmpeg.format = "MPEG4"
    scene.render.ffmpeg.codec = "H264"
    scene.render.ffmpeg.constant_rate_factor = "MEDIUM"
    scene.render.ffmpeg.audio_codec = "AAC" if has_sound(scene) else "NONE"
    scene.render.use_file_extension = False
    with (replacing(path) if atomic else contextlib.nullcontext(path)) as tmp, \
            _FrameCounter(progress, int(frame_end) - int(frame_start) + 1):
        scene.render.filepath = tmp
        bpy.ops.render.render(animation=True)
    return path


def contact_sheet(scene, frames, path, columns=6, labels=None, progress=None):
    """One tile per frame (e.g. one per mora), rendered and tiled into one PNG; progress(0, tiles)
    first, then progress(tiles done, tiles) after each tile."""
    path = os.path.abspath(path)
    folder = tempfile.mkdtemp(prefix="hyojo-sheet-")
    settings = scene.render.image_settings
    old_format = settings.file_format
    settings.file_format = "PNG"
    scene.render.use_stamp = bool(labels)
    scene.render.use_stamp_note = bool(labels)
    for flag in ("date", "time", "render_time", "frame", "scene", "camera", "lens", "filename", "memory"):
        setattr(scene.render, "use_stamp_" + flag, flag == "frame")
    tiles = []
    if progress is not None:
        progress(0, len(frames))
    try:
        for k, frame in enumerate(frames):
            scene.frame_set(int(frame))
            if labels:
                scene.render.stamp_note_text = labels[k]
            scene.render.filepath = os.path.join(folder, "tile_%04d.png" % k)
            bpy.ops.render.render(write_still=True)
            if progress is not None:
                progress(k + 1, len(frames))
            image = bpy.data.images.load(scene.render.filepath)
            w, h = image.size
            tile = np.empty(h * w * 4, np.float32)
            image.pixels.foreach_get(tile)  # pixels[:] builds a Python list of 1.2 M floats per tile
            tiles.append(tile.reshape(h, w, 4))
            bpy.data.images.remove(image)
        columns = min(columns, len(tiles))
        rows = (len(tiles) + columns - 1) // columns
        h, w = tiles[0].shape[:2]
        sheet = np.zeros((rows * h, columns * w, 4), np.float32)   # cells after the last tile stay transparent
        for k, tile in enumerate(tiles):
            r = rows - 1 - k // columns  # Blender images start at the bottom row
            sheet[r * h:(r + 1) * h, (k % columns) * w:(k % columns + 1) * w] = tile
        out = bpy.data.images.new("Hyojo contact sheet", columns * w, rows * h, alpha=True)
        out.pixels.foreach_set(sheet.ravel())
        out.file_format = "PNG"
        with replacing(path) as tmp:
            out.filepath_raw = tmp
            out.save()
        bpy.data.images.remove(out)
    finally:
        settings.file_format = old_format
        scene.render.use_stamp = False
        shutil.rmtree(folder, ignore_errors=True)
    return path, len(tiles), (columns, rows)
