"""Render operators: set up the preset on the active face, render the clip, render a contact sheet,
export the face and its speech as glTF."""
from ... import api
from ...core.progress import RenderProgress
from ..common import FaceOperator, Progress, report_failure


def _render_settings(context):
    """The Render section's settings as hyojo.api.setup_render's keywords."""
    s = context.scene.hyojo_render
    return dict(view=s.view, engine=s.engine, resolution=(s.resolution_x, s.resolution_y),
                fps=context.scene.render.fps, samples=s.samples, captions=s.captions)


def _frames_progress(progress, what):
    """A progress(done, total) of frames that drives Blender's progress bar and status text."""
    counter = {}

    def frames(done, total):
        if "line" not in counter or done == 0:  # a render starts: its clock starts
            counter.update(line=RenderProgress(total))
        line = counter["line"]
        while line.done < done:
            line.frame_done()
        progress(line.fraction, "%s %s" % (what, line.text()))
    return frames


def _report_parts(operator, obj):
    why = api.parts_missing_reason(obj)
    if why:
        operator.report({"INFO"}, why)


class HYOJO_OT_setup_render(FaceOperator):
    """Camera framed on the face, three-point lights, skin material with the scan colours"""
    bl_idname = "hyojo.setup_render"
    bl_label = "Set Up Camera and Lights"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        try:
            api.setup_render(context.scene, context.active_object, **_render_settings(context))
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        _report_parts(self, context.active_object)
        return {"FINISHED"}


class HYOJO_OT_render_clip(FaceOperator):
    """Render the speech on the timeline to an MP4 (with the voice when there is a sound strip)"""
    bl_idname = "hyojo.render_clip"
    bl_label = "Render Clip"

    def execute(self, context):
        progress = Progress(context, "Hyojo: clip")
        try:
            path = api.render_clip(context.scene, context.active_object, context.scene.hyojo_render.movie_path,
                                   progress=_frames_progress(progress, "frame"), **_render_settings(context))
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        self.report({"INFO"}, "Wrote %s" % path)
        return {"FINISHED"}


class HYOJO_OT_render_contact_sheet(FaceOperator):
    """Render one tile per mouth target of the speech and tile them into a PNG"""
    bl_idname = "hyojo.render_contact_sheet"
    bl_label = "Render Contact Sheet"

    def execute(self, context):
        progress = Progress(context, "Hyojo: contact sheet")
        try:
            path, tiles, _grid = api.render_contact_sheet(context.scene, context.active_object,
                                                          context.scene.hyojo_render.sheet_path,
                                                          progress=_frames_progress(progress, "tile"),
                                                          **_render_settings(context))
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        self.report({"INFO"}, "Wrote %s (%d tiles)" % (path, tiles))
        return {"FINISHED"}


class HYOJO_OT_export_gltf(FaceOperator):
    """Export the face with its expression keys as glTF morph targets and the speech as their animation"""
    bl_idname = "hyojo.export_gltf"
    bl_label = "Export glTF"

    def execute(self, context):
        progress = Progress(context, "Hyojo: glTF export")
        try:
            result = api.export_gltf(context.scene, context.active_object, context.scene.hyojo_render.gltf_path,
                                     progress=progress)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        self.report({"INFO"}, "Wrote %s (%d morph targets)" % (result["path"], len(result["targets"])))
        return {"FINISHED"}
