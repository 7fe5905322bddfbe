"""Sidebar section Animate."""
import bpy

from ..common import SidebarPanel


class HYOJO_PT_animate(SidebarPanel, bpy.types.Panel):
    bl_label = "Animate"
    bl_idname = "HYOJO_PT_animate"

    def draw(self, context):
        s = context.scene.hyojo_speech
        layout = self.layout
        layout.prop(s, "source")
        if s.source == "TEXT":
            layout.prop(s, "text")
            layout.prop(s, "rate")
        else:
            layout.prop(s, "timing_file")
        if s.source != "SCRIPT":
            layout.prop(s, "audio_file")
            layout.prop(s, "smile")
        row = layout.row(align=True)
        row.prop(s, "start_frame")
        row.prop(s, "easing_a")
        layout.operator("hyojo.animate_speech", icon="PLAY_SOUND")
