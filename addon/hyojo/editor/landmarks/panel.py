"""Sidebar section Landmarks: Auto Place, the landmarks by their names with a reference picture,
mirrored editing, Snap to Surface and one landmark onto a selected vertex."""
import os

import bpy

from ...blender.landmarks import landmark_empties
from ...core.fit.landmark_names import LABELS, PLACED_LANDMARKS, label
from ..common import SidebarPanel, draw_errors, draw_wrapped
from ..database.ops import LANDMARKS_FILE, SOURCE
from .property_group import settings

PICTURE = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "data",
                       "landmarks_reference.png")
_previews = {}


def reference_icon():
    """The reference picture's icon id (loaded once through bpy.utils.previews), or 0 without it."""
    if "collection" not in _previews:
        import bpy.utils.previews
        _previews["collection"] = bpy.utils.previews.new()
    collection = _previews["collection"]
    if "reference" not in collection:
        if not os.path.exists(PICTURE):
            return 0
        collection.load("reference", PICTURE, "IMAGE")
    return collection["reference"].icon_id


def release_previews():
    if "collection" in _previews:
        import bpy.utils.previews
        bpy.utils.previews.remove(_previews.pop("collection"))


class HYOJO_PT_landmarks(SidebarPanel, bpy.types.Panel):
    bl_label = "Landmarks"
    bl_idname = "HYOJO_PT_landmarks"

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            draw_wrapped(layout, context, "Select the face mesh", "INFO")
            return
        from ... import api
        layout.operator("hyojo.auto_landmarks", icon="SHADERFX")
        warning = api.landmark_warning(obj)
        if warning:
            draw_wrapped(layout, context, warning, "ERROR")
        empties = landmark_empties(obj)
        s = settings(obj)
        layout.operator("hyojo.snap_landmarks", icon="SNAP_FACE")
        layout.prop(s, "mirror", toggle=True, icon="MOD_MIRROR")
        layout.operator("hyojo.add_landmarks", icon="EMPTY_AXIS")
        layout.prop(s, "show_picture")
        if s.show_picture:
            icon = reference_icon()
            if icon:
                layout.template_icon(icon_value=icon, scale=9.0)
        if empties:
            col = layout.column(align=True)
            for number, name in enumerate(PLACED_LANDMARKS, 1):
                if name in empties:
                    row = col.row(align=True)
                    row.label(text="%d  %s" % (number, label(name)))
                    op = row.operator("hyojo.select_landmark", text="", icon="RESTRICT_SELECT_OFF")
                    op.landmark = name
            others = sorted(set(empties) - set(LABELS))
            if others:
                col.label(text="and %d more" % len(others))
            layout.operator_menu_enum("hyojo.snap_landmark_menu", "landmark", text="Place on Selected Vertex")
            if SOURCE in obj or LANDMARKS_FILE in obj:  # a database mesh: its landmarks file is rewritten
                layout.operator("hyojo.save_landmarks", icon="FILE_TICK")
        else:
            layout.label(text="No landmarks yet", icon="INFO")
        draw_errors(layout, context, __name__)


class HYOJO_OT_select_landmark(bpy.types.Operator):
    """Select this landmark's empty (to move it with G)"""
    bl_idname = "hyojo.select_landmark"
    bl_label = "Select Landmark"
    bl_options = {"REGISTER", "UNDO"}
    landmark: bpy.props.StringProperty(name="Landmark", description="The landmark to select")

    def execute(self, context):
        obj = context.active_object
        empty = landmark_empties(obj).get(self.landmark) if obj is not None else None
        if empty is None:
            self.report({"ERROR"}, "No landmark %r on the active mesh" % self.landmark)
            return {"CANCELLED"}
        for other in context.selected_objects:
            other.select_set(False)
        empty.select_set(True)
        return {"FINISHED"}


class HYOJO_OT_snap_landmark_menu(bpy.types.Operator):
    """Move the chosen landmark onto the selected vertex"""
    bl_idname = "hyojo.snap_landmark_menu"
    bl_label = "Place Landmark"
    bl_options = {"REGISTER", "UNDO"}

    def _items(self, context):
        obj = context.active_object
        if obj is None:
            return []
        return [(n, label(n), "Move %s onto the selected vertex" % label(n)) for n in PLACED_LANDMARKS
                if n in landmark_empties(obj)]

    landmark: bpy.props.EnumProperty(name="Landmark", items=_items, description="The landmark to move")

    def execute(self, context):
        return bpy.ops.hyojo.snap_landmark(landmark=self.landmark)
