"""Rendering a face inside Blender: the preset set up on it (framed by its face fit and landmarks,
with eyes and teeth for a face in the face pack's topology, and captions when asked), the speech
on its keys as a clip, and its mouth targets as a contact sheet. The render modules need bpy and
are imported on first use, so importing hyojo.api stays cheap."""
import contextlib
import json
import os
import shutil
import sys
import tempfile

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


def contact_sheet_tiles(obj):
    """[(frame, label)] of obj's speech: one tile per spoken mora (each frame once), labelled
    "utterance: kana", or one per full-weight key when the speech carries no morae."""
    from ..blender import speech_keys
    tiles, seen = [], set()
    for u in speech_keys.spoken_utterances(obj.data.shape_keys):
        for frame, kana in u["mora_frames"]:
            if frame not in seen:
                seen.add(frame)
                tiles.append((frame, "%s: %s" % (u["label"], kana)))
    return tiles or [(f, "frame %d" % f) for f in speech_keys.peak_frames(obj.data.shape_keys)]


def render_contact_sheet(scene, obj, path, progress=None, **setup):
    """One labelled tile per spoken mora of obj's speech (contact_sheet_tiles), tiled into a PNG
    after setup_render(scene, obj, **setup); progress(tiles done, tiles) after each. Returns
    (path, tiles, grid)."""
    from ..blender import render
    tiles = contact_sheet_tiles(obj)
    if not tiles:
        raise HyojoError("No Hyojo speech on %s; use Animate first" % obj.name)
    setup_render(scene, obj, **setup)
    return render.contact_sheet(scene, [f for f, _ in tiles], bpy_path(path), labels=[t for _, t in tiles],
                                progress=progress)


def clip_frames(scene, obj, which="SCENE", chosen=None):
    """(first, last) frame of a clip: the scene's range (SCENE), obj's speech (SPEECH; the scene's
    range when it has none) or `chosen` (CHOSEN, a (first, last) pair)."""
    from ..blender import speech_keys
    if which == "SPEECH":
        return speech_keys.utterance_range(obj.data.shape_keys) or (scene.frame_start, scene.frame_end)
    if which == "CHOSEN":
        first, last = (int(f) for f in chosen)
        if last < first:
            raise HyojoError("the clip's last frame %d is before its first %d" % (last, first))
        return first, last
    if which != "SCENE":
        raise HyojoError("unknown clip range %r (use SCENE, SPEECH or CHOSEN)" % which)
    return scene.frame_start, scene.frame_end


class BackgroundRender:
    """A clip or a contact sheet rendering in its own Blender (jobs/render_job.py) from a saved copy of
    the scene, so the artist's scene is never touched: poll() while it runs, finish() puts the file in
    place, cancel() stops it and leaves no file. The job's `done`, `total` and `text` say how far it is.
    `work` is what to render: {"kind": "clip", "frames": [first, last]} or {"kind": "sheet",
    "tiles": [[frame, label], ...]}."""

    def __init__(self, scene, obj, path, work, setup):
        from ..core.atomic import replacing
        from ..core.background_job import BackgroundJob
        import bpy
        self.path = os.path.abspath(bpy_path(path))
        os.makedirs(os.path.dirname(self.path), exist_ok=True)
        self.folder = tempfile.mkdtemp(prefix="hyojo-render-")
        self._output = contextlib.ExitStack()
        try:
            output = self._output.enter_context(replacing(self.path))   # renamed onto path by finish()
            copy = os.path.join(self.folder, "scene.blend")
            bpy.ops.wm.save_as_mainfile(filepath=copy, copy=True, relative_remap=True)
            job = os.path.join(self.folder, "job.json")
            with open(job, "w", encoding="utf-8") as f:
                json.dump(dict(work, object=obj.name, output=output, setup=setup, scene=scene.name), f,
                          ensure_ascii=False)
            script = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "jobs",
                                  "render_job.py")
            self.job = BackgroundJob([bpy.app.binary_path or sys.executable, "-b", "--factory-startup", copy,
                                      "--python", script, "--", job], what="%s render" % work["kind"])
        except BaseException as error:
            self._clean(error)
            raise

    def poll(self):
        return self.job.poll()

    def finish(self):
        """After the job ended: the file moved onto `path` (returned), or HyojoError with its reason."""
        try:
            self.job.check()
        except HyojoError as error:
            self._clean(error)
            raise
        self._output.close()
        shutil.rmtree(self.folder, ignore_errors=True)
        return self.path

    def cancel(self):
        self.job.cancel()
        self._clean(HyojoError("cancelled"))

    def wait(self, progress=None):
        """Blocks until done (progress(fraction, text) meanwhile) and returns the file's path."""
        try:
            self.job.wait(progress)
        except HyojoError:
            pass   # finish() cleans up and raises it
        return self.finish()

    def _clean(self, error):
        self._output.__exit__(type(error), error, None)   # removes the half-written file
        shutil.rmtree(self.folder, ignore_errors=True)


def _open_scene(scene):
    import bpy
    if scene != bpy.context.scene:   # the copy opens on the window's scene
        raise HyojoError("render the scene that is open (%s), not %s" % (bpy.context.scene.name, scene.name))


def start_render_clip(scene, obj, path, frames=None, setup=None):
    """Starts rendering frames (first, last) (default: the scene's range) of `scene` to the MP4
    `path` in a separate Blender; `setup` (setup_render's keywords) is used there only when the
    scene has no camera yet. Returns the BackgroundRender to watch."""
    _open_scene(scene)
    frames = frames or (scene.frame_start, scene.frame_end)
    return BackgroundRender(scene, obj, path, {"kind": "clip", "frames": [int(f) for f in frames]}, setup)


def start_render_contact_sheet(scene, obj, path, setup=None):
    """Starts rendering obj's contact sheet (a labelled tile per spoken mora, contact_sheet_tiles) to
    the PNG `path` in a separate Blender, like start_render_clip: `scene` is not touched (its stamp
    and output settings included), `setup` is used there only when the scene has no camera yet.
    Returns the BackgroundRender to watch."""
    _open_scene(scene)
    tiles = contact_sheet_tiles(obj)
    if not tiles:
        raise HyojoError("No Hyojo speech on %s; use Animate first" % obj.name)
    return BackgroundRender(scene, obj, path, {"kind": "sheet", "tiles": [[int(f), t] for f, t in tiles]}, setup)
