"""Rendering a face inside Blender: the preset set up on it (framed by its face fit and landmarks,
with eyes and teeth for a face in the face pack's topology, and captions when asked), the speech
on its keys as a clip, and its mouth targets as a contact sheet. The render modules need bpy and
are imported on first use, so importing hyojo.api stays cheap."""
from ..blender.landmarks import landmarks_from_empties
from ..blender.paths import bpy_path
from ..core.errors import HyojoError
from .face import binding_of


def add_face_parts(obj):
    """Eyes, teeth, gums and tongue for `obj` (blender.face_parts), their shape keys driven by
    obj's Hyojo keys; the parts object, or None when obj's mesh is not in the face pack's topology
    (see parts_missing_reason)."""
    from ..blender import face_parts
    return face_parts.add_face_parts(obj)


def parts_missing_reason(obj):
    """Why `obj` gets no eyes and teeth from the face pack, or None when it gets them."""
    from ..blender import face_parts
    from ..core.face_pack import load_face_pack
    pack = load_face_pack()
    if face_parts.has_pack_topology(obj, pack):
        return None
    return ("%s has %d vertices, not the face pack's %d: Hyojo adds no eyes or teeth to it (its own eye and "
            "teeth objects render as they are)" % (obj.name, len(obj.data.vertices), pack.skin_vertex_count))


def setup_render(scene, obj, landmarks=None, view="front", engine="EEVEE", resolution=(960, 720), fps=None,
                 samples=16, parts=True, captions=False):
    """Camera, lights, materials and render settings for the face `obj` (see blender.render.setup);
    `landmarks` (obj's coordinates) default to its landmark empties (or, for a face in the face
    pack's topology, the pack's), `fps` to the scene's. With `parts`, a face in the pack's topology
    gets its eyes and teeth; with `captions`, the words and morae of its speech are shown."""
    from ..blender import captions as caption_objects
    from ..blender import face_parts, render, shape_keys, speech_keys
    from ..core.face_pack import load_face_pack
    landmarks = landmarks or landmarks_from_empties(obj) or None
    pack = load_face_pack() if parts or landmarks is None else None
    in_pack_topology = pack is not None and face_parts.has_pack_topology(obj, pack)
    if landmarks is None and in_pack_topology:
        landmarks = pack.landmarks(shape_keys.basis_positions(obj))
    camera = render.setup(scene, obj, binding_of(obj), landmarks, view=view, engine=engine, resolution=resolution,
                          fps=scene.render.fps if fps is None else fps, samples=samples)
    if parts and in_pack_topology:
        face_parts.add_face_parts(obj, pack)
    if captions:
        spoken = speech_keys.spoken_utterances(obj.data.shape_keys)
        if not any(u["mora_frames"] for u in spoken):
            raise HyojoError("No Hyojo speech with words on %s to caption; use Animate first" % obj.name)
        caption_objects.add_captions(scene, camera, spoken, obj)
    else:
        caption_objects.remove_captions(scene)
    return camera


def render_clip(scene, obj, path, progress=None, **setup):
    """The frames of obj's speech (the scene's range when it has none) to an MP4, after
    setup_render(scene, obj, **setup); progress(frames done, frames) after each frame. Returns the path."""
    from ..blender import render, speech_keys
    span = speech_keys.utterance_range(obj.data.shape_keys) or (scene.frame_start, scene.frame_end)
    setup_render(scene, obj, **setup)
    return render.render_movie(scene, bpy_path(path), *span, progress=progress)


def render_contact_sheet(scene, obj, path, progress=None, **setup):
    """One tile per mouth target of obj's speech, tiled into a PNG after setup_render(scene, obj,
    **setup); progress(tiles done, tiles) after each. Returns (path, tiles, grid)."""
    from ..blender import render, speech_keys
    frames = speech_keys.peak_frames(obj.data.shape_keys)
    if not frames:
        raise HyojoError("No Hyojo speech on %s; use Animate first" % obj.name)
    setup_render(scene, obj, **setup)
    return render.contact_sheet(scene, frames, bpy_path(path), progress=progress)
