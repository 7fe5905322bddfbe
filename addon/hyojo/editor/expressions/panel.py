"""Sidebar section Expressions: target face, naming, live strength sliders."""
import bpy

from ..common import SidebarPanel, draw_errors, draw_wrapped, labelled

from ...blender import shape_keys
from ...core.expressions import LEARNT_EXPRESSIONS


class HYOJO_PT_expressions(SidebarPanel, bpy.types.Panel):
    bl_label = "Expressions"
    bl_idname = "HYOJO_PT_expressions"

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            draw_wrapped(layout, context, "Select the neutral face mesh", "INFO")
            return
        layout.label(text=obj.name, icon="MESH_DATA")
        labelled(layout, obj.hyojo, "naming")
        layout.operator("hyojo.add_expression_keys", icon="SHAPEKEY_DATA")
        names = shape_keys.hyojo_key_names(obj)
        if names:
            col = layout.column(align=True)
            for e in LEARNT_EXPRESSIONS:
                col.prop(obj.hyojo, "strength_" + e)
            layout.operator("hyojo.remove_expression_keys", icon="X")
        if context.scene.hyojo.model_error:  # a strength slider's, shown beside the sliders
            draw_wrapped(layout, context, context.scene.hyojo.model_error, "ERROR")
        draw_errors(layout, context, __name__)
