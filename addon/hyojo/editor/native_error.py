"""The one panel registered when the add-on cannot start (the native module cannot be loaded, or
the face pack is missing or damaged): what is wrong, how to fix it."""
import bpy

from .common import SidebarPanel


class HYOJO_PT_native_error(SidebarPanel, bpy.types.Panel):
    """Shown instead of everything else when the add-on cannot start."""
    bl_label = "Hyojo"
    bl_idname = "HYOJO_PT_native_error"
    title = "The native module cannot be loaded"
    message = ""

    def draw(self, context):
        col = self.layout.column()
        col.label(text=HYOJO_PT_native_error.title, icon="ERROR")
        for chunk in _wrap(HYOJO_PT_native_error.message, 60):
            col.label(text=chunk)


def _wrap(text, width):
    words, line = text.split(), ""
    for w in words:
        if len(line) + len(w) + 1 > width:
            yield line
            line = w
        else:
            line = (line + " " + w).strip()
    if line:
        yield line
