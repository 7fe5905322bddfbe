"""Sidebar section Render."""
import bpy

from ...blender.face_parts import has_pack_topology
from ...core.errors import HyojoError
from ..common import SidebarPanel, draw_errors, draw_wrapped, labelled


def _in_pack_topology(obj):
    try:
        return has_pack_topology(obj)
    except HyojoError:  # a damaged pack: the operators say so when used, the panel just draws
        return True


class HYOJO_PT_render(SidebarPanel, bpy.types.Panel):
    bl_label = "Render"
    bl_idname = "HYOJO_PT_render"

    def draw(self, context):
        s = context.scene.hyojo_render
        layout = self.layout
        col = layout.column(align=True)  # side by side "Three-quarter" is cut
        col.prop(s, "engine", text="")
        col.prop(s, "view", text="")
        # one number a row: two side by side cut their names off at the default width ("Widt", "Heig")
        column = layout.column(align=True)
        column.prop(s, "resolution_x")
        column.prop(s, "resolution_y")
        column.prop(s, "samples")
        layout.prop(s, "captions")
        layout.operator("hyojo.setup_render", icon="CAMERA_DATA")
        obj = context.active_object
        if obj is not None and obj.type == "MESH" and not _in_pack_topology(obj):
            draw_wrapped(layout, context, "No eyes or teeth: not the face pack's topology", "INFO")
        labelled(layout, s, "movie_path")
        labelled(layout, s, "clip_range")
        if s.clip_range == "CHOSEN":
            col = layout.column(align=True)
            col.prop(s, "clip_first")
            col.prop(s, "clip_last")
        job = context.window_manager.hyojo_render_job
        if job.running:
            layout.prop(job, "progress", text="Rendering", slider=True)
            if job.status:
                draw_wrapped(layout, context, job.status, "TIME")
            layout.operator("hyojo.cancel_render", icon="CANCEL")
        else:
            layout.operator("hyojo.render_clip", icon="RENDER_ANIMATION")
        labelled(layout, s, "sheet_path")
        layout.operator("hyojo.render_contact_sheet", icon="IMAGE_DATA")
        labelled(layout, s, "gltf_path")
        layout.operator("hyojo.export_gltf", icon="EXPORT")
        draw_errors(layout, context, __name__)
