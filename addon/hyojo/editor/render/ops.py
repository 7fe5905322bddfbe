"""Render operators: set up the preset on the active face, render the clip, render a contact sheet,
export the face and its speech as glTF."""
import bpy

from ... import api
from ..common import FaceOperator, Progress, report_failure


def _render_settings(context):
    """The Render section's settings as hyojo.api.setup_render's keywords."""
    s = context.scene.hyojo_render
    return dict(view=s.view, engine=s.engine, resolution=(s.resolution_x, s.resolution_y),
                fps=context.scene.render.fps, samples=s.samples, captions=s.captions)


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


# How often the modal Render Clip looks at its background Blender.
POLL_SECONDS = 0.25


def _start_clip(context):
    """The background render of the Render section's clip (hyojo.api.BackgroundRender)."""
    s = context.scene.hyojo_render
    frames = api.clip_frames(context.scene, context.active_object, s.clip_range, (s.clip_first, s.clip_last))
    return api.start_render_clip(context.scene, context.active_object, s.movie_path, frames,
                                 setup=_render_settings(context))


class _BackgroundRenderOperator(FaceOperator):
    """A render in a separate Blender (your scene is not changed): in a window a modal operator that
    shows its progress in the panel and stops on Esc or Cancel; without one (a script, blender -b)
    it renders and waits."""
    what = "render"  # the status text's name of it

    @classmethod
    def poll(cls, context):
        return super().poll(context) and not context.window_manager.hyojo_render_job.running

    def start(self, context):
        """The hyojo.api.BackgroundRender of what this operator renders."""
        raise NotImplementedError

    def execute(self, context):
        progress = Progress(context, "Hyojo: %s" % self.what)
        try:
            path = self.start(context).wait(progress)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        self.report({"INFO"}, "Wrote %s" % path)
        return {"FINISHED"}

    def invoke(self, context, event):
        if context.window is None:
            return self.execute(context)
        try:
            self._render = self.start(context)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        state = context.window_manager.hyojo_render_job
        state.running, state.cancel, state.progress, state.status = True, False, 0.0, "starting Blender"
        self._timer = context.window_manager.event_timer_add(POLL_SECONDS, window=context.window)
        context.window_manager.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        state = context.window_manager.hyojo_render_job
        if event.type == "ESC" or state.cancel:
            self._render.cancel()
            self._end(context)
            self.report({"WARNING"}, "%s cancelled; nothing written" % self.bl_label)
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        job = self._render.job
        state.progress, state.status = job.fraction, job.text
        _redraw(context)
        if self._render.poll() is None:
            return {"PASS_THROUGH"}
        self._end(context)
        try:
            path = self._render.finish()
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        self.report({"INFO"}, "Wrote %s" % path)
        return {"FINISHED"}

    def _end(self, context):
        context.window_manager.event_timer_remove(self._timer)
        state = context.window_manager.hyojo_render_job
        state.running, state.cancel, state.status = False, False, ""
        _redraw(context)


class HYOJO_OT_render_clip(_BackgroundRenderOperator):
    """Render the clip to an MP4 in a separate Blender (your scene is not changed): progress below, Esc or Cancel stops it"""
    bl_idname = "hyojo.render_clip"
    bl_label = "Render Clip"
    what = "clip"

    def start(self, context):
        return _start_clip(context)


def _redraw(context):
    for area in context.screen.areas if context.screen else []:
        if area.type == "VIEW_3D":
            area.tag_redraw()


class HYOJO_OT_cancel_render(bpy.types.Operator):
    """Stop the clip that is rendering (no movie is written)"""
    bl_idname = "hyojo.cancel_render"
    bl_label = "Cancel"

    @classmethod
    def poll(cls, context):
        return context.window_manager.hyojo_render_job.running

    def execute(self, context):
        context.window_manager.hyojo_render_job.cancel = True
        return {"FINISHED"}


class HYOJO_OT_render_contact_sheet(_BackgroundRenderOperator):
    """Render one labelled tile per spoken mora into a PNG in a separate Blender (your scene is not changed): progress below, Esc or Cancel stops it"""
    bl_idname = "hyojo.render_contact_sheet"
    bl_label = "Render Contact Sheet"
    what = "contact sheet"

    def start(self, context):
        return api.start_render_contact_sheet(context.scene, context.active_object,
                                              context.scene.hyojo_render.sheet_path, setup=_render_settings(context))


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
