"""Sidebar section Render."""
import bpy

from ..common import SidebarPanel


class HYOJO_PT_render(SidebarPanel, bpy.types.Panel):
    bl_label = "Render"
    bl_idname = "HYOJO_PT_render"

    def draw(self, context):
        s = context.scene.hyojo_render
        layout = self.layout
        row = layout.row(align=True)
        row.prop(s, "engine", text="")
        row.prop(s, "view", text="")
        row = layout.row(align=True)
        row.prop(s, "resolution_x")
        row.prop(s, "resolution_y")
        layout.prop(s, "samples")
        layout.operator("hyojo.setup_render", icon="CAMERA_DATA")
        layout.prop(s, "movie_path")
        layout.operator("hyojo.render_clip", icon="RENDER_ANIMATION")
        layout.prop(s, "sheet_path")
        layout.operator("hyojo.render_contact_sheet", icon="IMAGE_DATA")
        layout.prop(s, "gltf_path")
        layout.operator("hyojo.export_gltf", icon="EXPORT")
