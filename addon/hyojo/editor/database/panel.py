"""Sidebar section Database: the folder, what each subject has, and the raw-scan options."""
import bpy

from ...core.expressions import ALL_EXPRESSIONS
from ..common import SidebarPanel, draw_errors, labelled
from ..model.property_group import settings
from .property_group import FAILED, MISSING, PRESENT, REGISTERED

FLAG_ICONS = {MISSING: "X", PRESENT: "CHECKMARK", REGISTERED: "LINKED", FAILED: "ERROR"}
MAX_ROWS = 8  # subjects listed in the sidebar; the rest are counted
SHORT = {"neutral": "N", "a": "a", "i": "i", "u": "u", "e": "e", "o": "o", "smile_closed": "S", "smile_open": "O"}


class HYOJO_PT_database(SidebarPanel, bpy.types.Panel):
    bl_label = "Database"
    bl_idname = "HYOJO_PT_database"

    def draw(self, context):
        s = settings(context)
        layout = self.layout
        # a path under its own label and one button a row: side by side they read "Data...", "Scan Dat..."
        labelled(layout, s, "database_dir")
        col = layout.column(align=True)
        col.operator("hyojo.scan_database", icon="VIEWZOOM")
        col.operator("hyojo.import_database", icon="IMPORT")
        for prop in ("template_mesh", "template_landmarks", "shape_prior"):
            labelled(layout, s, prop)
        if s.shape_prior:
            col = layout.column(align=True)
            col.prop(s, "shape_prior_modes")
            col.prop(s, "shape_prior_weight")
        labelled(layout, s, "blendshapes")
        layout.prop(s, "skip_failed")
        if s.database_rows:
            _draw_rows(layout, s.database_rows)
        draw_errors(layout, context, __name__)


def _draw_rows(layout, rows):
    """One line per subject: an icon per expression (see FLAG_ICONS), at most MAX_ROWS lines."""
    split = layout.split(factor=0.3)
    split.label(text="")
    header = split.row(align=True)
    for e in ALL_EXPRESSIONS:
        header.label(text=SHORT[e])
    for row in rows[:MAX_ROWS]:
        split = layout.split(factor=0.3)
        split.label(text=row.name)
        icons = split.row(align=True)
        for flag in row.present:
            icons.label(text="", icon=FLAG_ICONS.get(flag, "X"))
    if len(rows) > MAX_ROWS:
        layout.label(text="... %d subjects in all" % len(rows))
