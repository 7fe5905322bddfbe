"""The one panel registered when the native module cannot be loaded: what is wrong, how to fix it."""
import bpy

from .common import SidebarPanel


class HYOJO_PT_native_error(SidebarPanel, bpy.types.Panel):
    """Shown instead of everything else when the native module cannot be loaded."""
    bl_label = "Hyojo"
    bl_idname = "HYOJO_PT_native_error"
    message = ""

    def draw(self, context):
        col = self.layout.column()
        col.label(text="The native module cannot be loaded", icon="ERROR")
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
