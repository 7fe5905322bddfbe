"""Rendering a face inside Blender: the preset set up on it (framed by its face fit and landmarks),
the speech on its keys as a clip, and its mouth targets as a contact sheet. The render modules
need bpy and are imported on first use, so importing hyojo.api stays cheap."""
from ..blender.landmarks import landmarks_from_empties
from ..blender.paths import bpy_path
from ..core.errors import HyojoError
from .face import binding_of


def setup_render(scene, obj, landmarks=None, view="front", engine="EEVEE", resolution=(960, 720), fps=None,
                 samples=16):
    """Camera, lights, material and render settings for the face `obj` (see blender.render.setup);
    `landmarks` (obj's coordinates) default to its landmark empties, `fps` to the scene's."""
    from ..blender import render
    return render.setup(scene, obj, binding_of(obj), landmarks or landmarks_from_empties(obj) or None, view=view,
                        engine=engine, resolution=resolution, fps=scene.render.fps if fps is None else fps,
                        samples=samples)


def render_clip(scene, obj, path, **setup):
    """The frames of obj's speech (the scene's range when it has none) to an MP4, after
    setup_render(scene, obj, **setup); returns the path."""
    from ..blender import render, speech_keys
    span = speech_keys.utterance_range(obj.data.shape_keys) or (scene.frame_start, scene.frame_end)
    setup_render(scene, obj, **setup)
    return render.render_movie(scene, bpy_path(path), *span)


def render_contact_sheet(scene, obj, path, **setup):
    """One tile per mouth target of obj's speech, tiled into a PNG after setup_render(scene, obj,
    **setup); returns (path, tiles, grid)."""
    from ..blender import render, speech_keys
    frames = speech_keys.peak_frames(obj.data.shape_keys)
    if not frames:
        raise HyojoError("No Hyojo speech on %s; use Animate first" % obj.name)
    setup_render(scene, obj, **setup)
    return render.contact_sheet(scene, frames, bpy_path(path))
