"""Sidebar sections Database and Model."""
import bpy

from ..common import SidebarPanel

from ...core.expressions import ALL_EXPRESSIONS
from .property_group import settings

FLAG_ICONS = {"0": "X", "1": "CHECKMARK", "R": "LINKED", "F": "ERROR"}  # missing, present, registered, failed
MAX_ROWS = 8  # subjects listed in the sidebar; the rest are counted
SHORT = {"neutral": "N", "a": "a", "i": "i", "u": "u", "e": "e", "o": "o", "smile_closed": "S", "smile_open": "O"}


class HYOJO_PT_database(SidebarPanel, bpy.types.Panel):
    bl_label = "Database"
    bl_idname = "HYOJO_PT_database"

    def draw(self, context):
        s = settings(context)
        layout = self.layout
        layout.prop(s, "database_dir")
        row = layout.row(align=True)
        row.operator("hyojo.scan_database", icon="VIEWZOOM")
        row.operator("hyojo.import_database", icon="IMPORT")
        layout.operator("hyojo.save_landmarks", icon="FILE_TICK")
        col = layout.column(align=True)
        col.prop(s, "template_mesh")
        col.prop(s, "template_landmarks")
        col.prop(s, "shape_prior")
        if s.shape_prior:
            col.prop(s, "shape_prior_modes")
            col.prop(s, "shape_prior_weight")
        col.prop(s, "blendshapes")
        col.prop(s, "skip_failed")
        if s.database_rows:
            split = layout.split(factor=0.3)
            split.label(text="")
            header = split.row(align=True)
            for e in ALL_EXPRESSIONS:
                header.label(text=SHORT[e])
            for row in s.database_rows[:MAX_ROWS]:
                split = layout.split(factor=0.3)
                split.label(text=row.name)
                icons = split.row(align=True)
                for flag in row.present:
                    icons.label(text="", icon=FLAG_ICONS.get(flag, "X"))
            if len(s.database_rows) > MAX_ROWS:
                layout.label(text="... %d subjects in all" % len(s.database_rows))


class HYOJO_PT_model(SidebarPanel, bpy.types.Panel):
    bl_label = "Model"
    bl_idname = "HYOJO_PT_model"

    def draw(self, context):
        s = settings(context)
        layout = self.layout
        layout.prop(s, "model_path")
        layout.prop(s, "method")
        row = layout.row(align=True)
        row.prop(s, "components")
        row.prop(s, "variance")
        layout.prop(s, "show_advanced")
        if s.show_advanced:
            col = layout.column(align=True)
            col.prop(s, "svm_c")
            col.prop(s, "svm_gamma")
            col.prop(s, "delta")
        row = layout.row(align=True)
        row.operator("hyojo.build_model", icon="MODIFIER")
        row.operator("hyojo.load_model", icon="FILE_FOLDER")
        row.operator("hyojo.save_model_as", icon="FILE_TICK", text="")
        if s.model_loaded:
            box = layout.box()
            box.label(text="%d subjects, %s" % (s.model_subjects, s.model_method))
            box.label(text="K = %d components (%.1f%% variance)" % (s.model_components, 100 * s.model_explained))
            box.label(text="Cross-validated accuracy %.1f%%" % (100 * s.model_accuracy))
        else:
            layout.label(text="No model loaded", icon="INFO")
        layout.operator("hyojo.show_error_details", icon="ERROR")
