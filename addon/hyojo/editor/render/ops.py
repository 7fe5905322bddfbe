"""Render operators: set up the preset on the active face, render the clip, render a contact sheet."""
import bpy

from ... import api
from ...blender import render
from ...blender.speech_keys import UTTERANCE_TAG
from ..common import Progress, report_failure


def _setup(context):
    s, obj = context.scene.hyojo_render, context.active_object
    binding = api.binding_of(obj)
    landmarks = api.landmarks_from_empties(obj) or None
    render.setup(context.scene, obj, binding, landmarks, view=s.view, engine=s.engine,
                 resolution=(s.resolution_x, s.resolution_y), fps=context.scene.render.fps, samples=s.samples)


def _speech_range(obj):
    key = obj.data.shape_keys
    strips = [st for t in key.animation_data.nla_tracks for st in t.strips
              if st.action is not None and UTTERANCE_TAG in st.action] if key and key.animation_data else []
    if not strips:
        return None
    return int(min(st.frame_start for st in strips)), int(max(st.frame_end for st in strips))


class _FaceOperator(bpy.types.Operator):
    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"


class HYOJO_OT_setup_render(_FaceOperator):
    """Camera framed on the face, three-point lights, skin material with the scan colours"""
    bl_idname = "hyojo.setup_render"
    bl_label = "Set Up Camera and Lights"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        try:
            _setup(context)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        return {"FINISHED"}


class HYOJO_OT_render_clip(_FaceOperator):
    """Render the speech on the timeline to an MP4 (with the voice when there is a sound strip)"""
    bl_idname = "hyojo.render_clip"
    bl_label = "Render Clip"

    def execute(self, context):
        scene, obj = context.scene, context.active_object
        span = _speech_range(obj) or (scene.frame_start, scene.frame_end)
        try:
            _setup(context)
            path = render.render_movie(scene, api.bpy_path(scene.hyojo_render.movie_path), *span)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        self.report({"INFO"}, "Wrote %s" % path)
        return {"FINISHED"}


class HYOJO_OT_render_contact_sheet(_FaceOperator):
    """Render one tile per mouth target of the speech and tile them into a PNG"""
    bl_idname = "hyojo.render_contact_sheet"
    bl_label = "Render Contact Sheet"

    def execute(self, context):
        scene, obj = context.scene, context.active_object
        key = obj.data.shape_keys
        frames = []
        if key and key.animation_data:
            for track in key.animation_data.nla_tracks:
                for strip in track.strips:
                    action = strip.action
                    if action is None or UTTERANCE_TAG not in action:
                        continue
                    # Frames where a channel peaks at a key value of 1 or the mouth closes.
                    fcurves = list(action.fcurves)
                    first = fcurves[0]
                    for k in range(len(first.keyframe_points)):
                        values = [fc.keyframe_points[k].co[1] for fc in fcurves]
                        if max(values) > 0.999:
                            frames.append(int(strip.frame_start + first.keyframe_points[k].co[0]))
        if not frames:
            self.report({"ERROR"}, "No Hyojo speech on %s; use Animate first" % obj.name)
            return {"CANCELLED"}
        progress = Progress(context, "Hyojo: contact sheet")
        try:
            _setup(context)
            path, tiles, _grid = render.contact_sheet(scene, sorted(set(frames)),
                                                      api.bpy_path(scene.hyojo_render.sheet_path))
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        self.report({"INFO"}, "Wrote %s (%d tiles)" % (path, tiles))
        return {"FINISHED"}
