"""Sidebar section Expressions: target face, naming, live strength sliders, landmarks."""
import bpy

from ..common import SidebarPanel

from ...blender import shape_keys
from ...blender.landmarks import landmarks_from_empties
from ...core.expressions import LEARNT_EXPRESSIONS


class HYOJO_PT_expressions(SidebarPanel, bpy.types.Panel):
    bl_label = "Expressions"
    bl_idname = "HYOJO_PT_expressions"

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            layout.label(text="Select the neutral face mesh", icon="INFO")
            return
        layout.label(text=obj.name, icon="MESH_DATA")
        layout.prop(obj.hyojo, "naming")
        layout.operator("hyojo.add_expression_keys", icon="SHAPEKEY_DATA")
        names = shape_keys.hyojo_key_names(obj)
        if names:
            col = layout.column(align=True)
            for e in LEARNT_EXPRESSIONS:
                col.prop(obj.hyojo, "strength_" + e)
            layout.operator("hyojo.remove_expression_keys", icon="X")
        box = layout.box()
        landmarks = landmarks_from_empties(obj)
        box.label(text="Landmarks: %d placed" % len(landmarks))
        box.operator("hyojo.add_landmarks", icon="EMPTY_AXIS")
        if landmarks:
            box.operator_menu_enum("hyojo.snap_landmark_menu", "landmark", text="Place on Selected Vertex")


class HYOJO_OT_snap_landmark_menu(bpy.types.Operator):
    """Move the chosen landmark onto the selected vertex"""
    bl_idname = "hyojo.snap_landmark_menu"
    bl_label = "Place Landmark"
    bl_options = {"REGISTER", "UNDO"}

    def _items(self, context):
        obj = context.active_object
        return [(n, n, "") for n in sorted(landmarks_from_empties(obj))] if obj else []

    landmark: bpy.props.EnumProperty(name="Landmark", items=_items)

    def execute(self, context):
        return bpy.ops.hyojo.snap_landmark(landmark=self.landmark)
