"""Sidebar section Animate."""
import bpy

from ... import api
from ..common import SidebarPanel, draw_errors, draw_wrapped, labelled

iface_ = bpy.app.translations.pgettext_iface


class HYOJO_PT_animate(SidebarPanel, bpy.types.Panel):
    bl_label = "Animate"
    bl_idname = "HYOJO_PT_animate"

    def draw(self, context):
        s = context.scene.hyojo_speech
        layout = self.layout
        layout.prop(s, "source")
        if s.source in ("TEXT", "ESPEAK", "RECORDING"):
            labelled(layout, s, "text")
        if s.source == "TEXT":
            layout.prop(s, "rate")
        elif s.source == "ESPEAK":
            col = layout.column(align=True)  # one number a row: side by side "Voice Rate" is cut
            col.prop(s, "voice_rate")
            col.prop(s, "voice_pitch")
        elif s.source != "RECORDING":
            labelled(layout, s, "timing_file")
        if s.source != "SCRIPT":
            labelled(layout, s, "audio_file")
            layout.prop(s, "smile")
        layout.prop(s, "start")
        if s.start == "FRAME" or context.active_object is None or api.next_start_frame(context.active_object) is None:
            layout.prop(s, "start_frame")
        else:
            layout.label(text=iface_("Starts at frame %d") % api.next_start_frame(context.active_object))
        layout.prop(s, "easing_a")
        row = layout.row()
        row.prop(s, "blinks")
        row.prop(s, "baked")
        layout.prop(s, "markers")
        if s.source in ("TEXT", "ESPEAK", "RECORDING", "SCRIPT"):
            layout.prop(s, "spelling")
        layout.operator("hyojo.animate_speech", icon="PLAY_SOUND")
        if s.reading_warnings:
            # words read by a fallback (or skipped): the user may want to write them in kana
            draw_wrapped(layout, context, s.reading_warnings, "ERROR")
        draw_errors(layout, context, __name__)
