"""What every operator shares: turning errors into reports with a details dialog, and progress."""
import textwrap
import traceback

import bpy

from ..core.errors import HyojoError


def report_failure(operator, error):
    """Report an error in the status bar; keep the traceback for the details dialog, and the section
    of the operator that failed, whose panel shows the error."""
    wm = bpy.context.window_manager
    wm.hyojo_last_error_section = section_of(type(operator).__module__)
    if isinstance(error, HyojoError):
        message = str(error)
        wm.hyojo_last_error = message
    else:
        message = "%s: %s (Error Details, in the sidebar beside it, shows the traceback)" % (type(error).__name__, error)
        wm.hyojo_last_error = traceback.format_exc()
    operator.report({"ERROR"}, message)
    return {"CANCELLED"}


class FaceOperator(bpy.types.Operator):
    """Base of the operators that work on the active mesh (the face)."""

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"


class ObjectModeFaceOperator(FaceOperator):
    """Shape keys and landmarks are edited on the object, so these wait for Object Mode."""

    @classmethod
    def poll(cls, context):
        return super().poll(context) and context.mode == "OBJECT"


class SidebarPanel:
    """Where every Hyojo panel lives: the 3D view's sidebar, tab Hyojo."""
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Hyojo"


# The sidebar's width less its tabs and the panel's margins (229 - 172 pixels at UI scale 1, measured in
# Blender 3.4); a box takes 12 more, a label's icon 25.
SIDEBAR_CHROME = 57
DEFAULT_SIDEBAR_WIDTH = 229
BOX_AND_ICON = 12 + 25
# The UI draws hinted glyphs, which can be wider than blf measures them ("Method:" measures 40
# pixels and is cut where "Mxxxxx:", 42, fits): lines are wrapped with this much room to spare.
HINTED_GLYPHS = 1.1


def draw_wrapped(layout, context, text, icon="NONE"):
    """A message as lines that each fit the sidebar's width (a label shows one line and cuts the rest
    off), in a box; the first line carries the icon, the others are indented to match."""
    import blf
    scale = context.preferences.view.ui_scale
    region = getattr(context, "region", None)
    width = (region.width if region is not None else DEFAULT_SIDEBAR_WIDTH * scale) - (SIDEBAR_CHROME + BOX_AND_ICON) * scale
    blf.size(0, context.preferences.ui_styles[0].widget.points * scale)
    box = layout.box()
    column = box.column(align=True)
    for k, line in enumerate(wrap_to_width(bpy.app.translations.pgettext_iface(text), width,
                                           lambda t: HINTED_GLYPHS * blf.dimensions(0, t)[0])):
        column.label(text=line, icon=icon if k == 0 else "BLANK1", translate=False)
    return box


def wrap_to_width(text, width, measure):
    """Lines of at most `width` as `measure` says, broken at spaces, or anywhere in a word that has
    no room of its own (Japanese has no spaces)."""
    lines = []
    for paragraph in text.splitlines() or [""]:
        line = ""
        for char in paragraph:
            if measure(line + char) <= width or not line:
                line += char
                continue
            cut = line.rfind(" ")
            if char == " " or cut <= 0:
                lines.append(line.rstrip())
                line = "" if char == " " else char
            else:
                lines.append(line[:cut])
                line = line[cut + 1:] + char
        lines.append(line)
    return lines


def labelled(layout, data, prop):
    """A field under its own label: at the sidebar's default width a label beside a field has
    about 45 pixels and cuts off longer words ("Fram...", "テキ...")."""
    column = layout.column(align=True)
    column.label(text=data.bl_rna.properties[prop].name)
    column.prop(data, prop, text="")
    return column


def section_of(module_name):
    """The sidebar section a module of editor/ belongs to: hyojo.editor.model.ops -> "model"."""
    return module_name.split(".")[-2]


def draw_errors(layout, context, module_name):
    """The last error, in the panel of the step that failed (module_name: the panel's __name__): its
    message wrapped to the sidebar, Error Details for the whole of it, and a button to dismiss it."""
    wm = context.window_manager
    if not wm.hyojo_last_error or wm.hyojo_last_error_section != section_of(module_name):
        return
    lines = [line for line in wm.hyojo_last_error.splitlines() if line.strip()]
    # a traceback's last line says what went wrong; a Hyojo error's first line does
    message = lines[-1] if lines[0].startswith("Traceback") else lines[0]
    box = draw_wrapped(layout, context, message, "ERROR")
    row = box.row(align=True)
    row.operator("hyojo.show_error_details", icon="TEXT")
    row.operator("hyojo.dismiss_error", text="", icon="X")


class HYOJO_OT_dismiss_error(bpy.types.Operator):
    """Hide the last error's box (Error Details still shows it until the next error)"""
    bl_idname = "hyojo.dismiss_error"
    bl_label = "Dismiss Error"

    def execute(self, context):
        context.window_manager.hyojo_last_error_section = ""
        return {"FINISHED"}


class Progress:
    """Blender's progress bar and status text for long work, as a (fraction, text) callback."""
    STEPS = 1000  # the bar's resolution: a tenth of a percent

    def __init__(self, context, label):
        self.wm = context.window_manager
        self.workspace = getattr(context, "workspace", None)
        self.label = label
        self.wm.progress_begin(0, self.STEPS)

    def __call__(self, fraction, text):
        self.wm.progress_update(int(self.STEPS * max(0.0, min(1.0, fraction))))
        if self.workspace is not None:
            self.workspace.status_text_set("%s: %d%% %s" % (self.label, round(100 * fraction), text))

    def end(self):
        self.wm.progress_end()
        if self.workspace is not None:
            self.workspace.status_text_set(None)


# Characters a line of the 700-pixel Error Details dialog holds at Blender's default text size.
ERROR_LINE_CHARS = 90


class HYOJO_OT_show_error_details(bpy.types.Operator):
    """Show the details of Hyojo's last error"""
    bl_idname = "hyojo.show_error_details"
    bl_label = "Error Details"

    def execute(self, context):
        return {"FINISHED"}

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self, width=700)

    def draw(self, context):
        # the whole message, wrapped to the dialog's width (a label shows one line and cuts it off)
        for line in (context.window_manager.hyojo_last_error or "No error.").splitlines():
            for piece in textwrap.wrap(line, ERROR_LINE_CHARS, subsequent_indent="    ") or [""]:
                self.layout.label(text=piece)
