"""A stand-in for Blender's UILayout that records what a panel draws and gives each label the width
Blender 3.4 gives it in the sidebar, so a test can measure every label with blf.

Blender's layout, as it lays out a sidebar panel (interface_layout.cc) and as measured in
screenshots of Blender 3.4 under Xvfb at UI scale 1 (a box and labels of growing length drawn in
the sidebar at its default width, 229 pixels):
* the panel's layout is 172 pixels wide (the region less the tabs, the panel's margins);
* in a row every item with text asks for 10 units and an icon-only one for 1 unit (fixed at 20
  pixels); the free width is shared in proportion; items of a row that is not aligned are 5
  pixels apart;
* a property drawn with its name (a string, enum or pointer: "Name:" then the field) gives the
  name a quarter of the width;
* a number field shows "Name  value" between its arrows, and cuts the name first, silently.
The margins below are where the ellipsis (or the cut) began in those screenshots."""
import bpy

iface_ = bpy.app.translations.pgettext_iface

SIDEBAR_LAYOUT_WIDTH = 172  # pixels, the layout of a panel in a 229-pixel sidebar with tabs
UNIT = 20                   # UI_UNIT_X at UI scale 1
TEXT_ITEM_UNITS = 10        # what an item with text asks for in a row (ui_text_icon_width)
ROW_SPACE = 5               # between the items of a row that is not aligned
BOX_PADDING = 6             # a box's inner margin, each side
LABEL_MARGIN = 3            # a label's text, without an icon
ICON_LABEL_MARGIN = 25      # a label's text after its icon
BUTTON_MARGIN = 6           # a button's centred text
ICON_BUTTON_MARGIN = 28     # a button's text after its icon
CHECKBOX_MARGIN = 25        # a checkbox's text after the box
DROPDOWN_MARGIN = 30        # a drop-down's text before its arrow
NUMBER_MARGIN = 40          # a number field's arrows and the gap between name and value
NAME_SHARE = 0.25           # of a "Name: field" row, the name's


class Check:
    """One piece of text and the pixels Blender gives it."""

    def __init__(self, text, width, where):
        self.text, self.width, self.where = text, width, where


class _OperatorProperties:
    """What layout.operator returns: the operator's properties, set and forgotten here."""

    def __setattr__(self, name, value):
        pass


class RecordingLayout:
    """Records a panel's draw calls as a tree; checks() lays the tree out at a width."""

    def __init__(self, kind="column", align=False, factor=0.0):
        self.__dict__.update(kind=kind, align=align, factor=factor, items=[])

    def __setattr__(self, name, value):  # enabled, active, alert, scale_y...: no effect on widths
        pass

    def _sub(self, kind, align=False, factor=0.0):
        layout = RecordingLayout(kind, align, factor)
        self.items.append(layout)
        return layout

    def row(self, align=False, **_):
        return self._sub("row", align)

    def column(self, align=False, **_):
        return self._sub("column", align)

    def box(self):
        return self._sub("box")

    def split(self, factor=0.0, align=False):
        return self._sub("split", align, factor)

    def separator(self, **_):
        pass

    def template_icon(self, **_):
        pass

    def label(self, text="", icon="NONE", icon_value=0, translate=True, **_):
        has_icon = icon != "NONE" or icon_value != 0
        text = iface_(text) if translate else text
        self.items.append(_Leaf(text, has_icon, (ICON_LABEL_MARGIN if has_icon else LABEL_MARGIN,), "label"))

    def operator(self, operator, text=None, icon="NONE", icon_value=0, translate=True, **_):
        if text is None:
            module, name = operator.split(".")
            text = iface_(getattr(getattr(bpy.ops, module), name).get_rna_type().name, "Operator")
        elif translate:
            text = iface_(text, "Operator")
        self.items.append(_button(text, icon != "NONE" or icon_value != 0, operator))
        return _OperatorProperties()

    def operator_menu_enum(self, operator, property, text="", icon="NONE", **_):
        margin = DROPDOWN_MARGIN + (ICON_BUTTON_MARGIN - BUTTON_MARGIN if icon != "NONE" else 0)
        self.items.append(_Leaf(iface_(text), icon != "NONE", (margin,), operator))

    def prop(self, data, property, text=None, icon="NONE", toggle=-1, expand=False, icon_only=False, slider=False,
             translate=True, **_):
        rna = data.bl_rna.properties[property]
        name = iface_(rna.name) if text is None else (iface_(text) if translate else text)
        where = "%s.%s" % (data.bl_rna.identifier, property)
        has_icon = icon != "NONE"
        if icon_only:
            self.items.append(_Leaf("", True, (0,), where))
        elif rna.type == "BOOLEAN":
            self.items.append(_button(name, has_icon, where) if toggle is True or toggle == 1 else
                              _Leaf(name, True, (CHECKBOX_MARGIN,), where))
        elif rna.type in ("INT", "FLOAT"):
            self.items.append(_Leaf(name, False, (NUMBER_MARGIN + text_width(_number_text(data, rna)),), where))
        elif rna.type == "ENUM" and expand:
            row = self._sub("row", align=True)
            for item in rna.enum_items:
                row.items.append(_button(iface_(item.name), False, where))
        else:
            self.items.append(_NamedField(name, rna, where))


class _Leaf:
    """A button or label: its text fits when it is at most the cell's width less the margin."""

    def __init__(self, text, has_icon, margins, where):
        self.text, self.has_icon, self.margins, self.where = text, has_icon, margins, where

    @property
    def icon_only(self):
        return not self.text

    def checks(self, width):
        return [Check(self.text, width - self.margins[0], self.where)] if self.text else []


class _NamedField(_Leaf):
    """A string, enum or pointer with its name before it: the name and (an enum's) every choice."""

    def __init__(self, name, rna, where):
        super().__init__(name, False, (LABEL_MARGIN,), where)
        self.rna = rna

    @property
    def icon_only(self):
        return False

    def checks(self, width):
        field = width
        found = []
        if self.text:
            found.append(Check(self.text + ":", NAME_SHARE * width - LABEL_MARGIN, self.where))
            field = (1 - NAME_SHARE) * width
        if self.rna.type == "ENUM":
            found += [Check(iface_(item.name), field - DROPDOWN_MARGIN, "%s = %s" % (self.where, item.identifier))
                      for item in self.rna.enum_items]
        return found


def _button(text, has_icon, where):
    return _Leaf(text, has_icon, (ICON_BUTTON_MARGIN if has_icon else BUTTON_MARGIN,), where)


def _number_text(data, rna):
    """The value as the field shows it (an int as it is, a float to its precision, pixels with px)."""
    value = getattr(data, rna.identifier)
    if rna.type == "INT":
        return "%d%s" % (value, " px" if rna.subtype == "PIXEL" else "")
    return "%.*f" % (rna.precision, value)


def checks(layout, width=SIDEBAR_LAYOUT_WIDTH):
    """Every text the recorded layout draws, with the pixels it gets at this width."""
    if isinstance(layout, _Leaf):
        return layout.checks(width)
    if layout.kind == "box":
        width -= 2 * BOX_PADDING
    if layout.kind in ("column", "box"):
        return [c for item in layout.items for c in checks(item, width)]
    return [c for item, cell in zip(layout.items, _cells(layout, width)) for c in checks(item, cell)]


def _cells(layout, width):
    """The widths Blender's row (or split) gives its items."""
    n = len(layout.items)
    if not n:
        return []
    if layout.kind == "split":
        first = layout.factor * width if layout.factor else width / n
        return [first] + [(width - first) / max(n - 1, 1)] * (n - 1)
    free = width - (0 if layout.align else ROW_SPACE * (n - 1))
    fixed = [isinstance(item, _Leaf) and item.icon_only for item in layout.items]
    free -= UNIT * sum(fixed)
    share = free / max(n - sum(fixed), 1)
    return [UNIT if f else share for f in fixed]


from hyojo.editor.common import HINTED_GLYPHS as HINTING_MARGIN  # noqa: E402  (the panels' own wrapping margin)


def text_width(text):
    """The width the text needs in pixels in Blender's UI font at UI scale 1 (HINTING_MARGIN included)."""
    import blf
    points = bpy.context.preferences.ui_styles[0].widget.points
    blf.size(0, points)
    return HINTING_MARGIN * blf.dimensions(0, text)[0]


def hyojo_panels():
    """The add-on's sidebar panels, as registered."""
    from hyojo import blender_classes
    return [cls for cls in blender_classes._registered
            if issubclass(cls, bpy.types.Panel) and getattr(cls, "bl_category", "") == "Hyojo"]


def draw(panel_class, context):
    """The recorded layout of one panel's draw in this context."""
    class Panel:
        layout = RecordingLayout()
    panel_class.draw(Panel, context)
    return Panel.layout
