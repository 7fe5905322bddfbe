"""Sidebar section Model."""
import bpy

from ..common import SidebarPanel, draw_errors, draw_wrapped, labelled

iface_ = bpy.app.translations.pgettext_iface
from .property_group import settings


def _missing_model(model_path):
    """(what the panel says, icon) when the model file is not where its path points, or None."""
    import os
    from ...blender.paths import absolute_path
    path = absolute_path(model_path)
    if path is None:
        return ("Unsaved .blend: Build asks where the model goes", "INFO") if model_path else None
    return None if os.path.exists(path) else ("Model not found: %s" % os.path.basename(path), "ERROR")


class HYOJO_PT_model(SidebarPanel, bpy.types.Panel):
    bl_label = "Model"
    bl_idname = "HYOJO_PT_model"

    def draw(self, context):
        s = settings(context)
        layout = self.layout
        labelled(layout, s, "model_path")
        labelled(layout, s, "method")
        # one number a row: side by side their names are cut ("Compo")
        col = layout.column(align=True)
        col.prop(s, "components")
        col.prop(s, "variance")
        layout.prop(s, "show_advanced")
        if s.show_advanced:
            col = layout.column(align=True)
            col.prop(s, "svm_c")
            col.prop(s, "svm_gamma")
            col.prop(s, "delta")
        layout.operator("hyojo.build_model", icon="MODIFIER")
        row = layout.row(align=True)
        row.operator("hyojo.load_model", icon="FILE_FOLDER")
        row.operator("hyojo.save_model_as", icon="FILE_TICK", text="")
        missing = _missing_model(s.model_path)
        if missing:
            box = draw_wrapped(layout, context, missing[0], missing[1])
            box.operator("hyojo.load_model", text="Locate Model", icon="VIEWZOOM")
        if s.model_loaded:
            box = layout.box()
            box.label(text=iface_("%d subjects, %s") % (s.model_subjects, s.model_method), translate=False)
            box.label(text=iface_("%d components") % s.model_components, translate=False)
            box.label(text=iface_("%.1f%% of the variance") % (100 * s.model_explained), translate=False)
            box.label(text=iface_("Cross-validated: %.1f%%") % (100 * s.model_accuracy), translate=False)
        else:
            layout.label(text="No model loaded", icon="INFO")
        draw_errors(layout, context, __name__)
