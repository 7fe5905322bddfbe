"""Every operator and every property the add-on registers has a tooltip (its description), and no
label uses the paper's notation where an artist's word belongs."""
import re

import pytest

bpy = pytest.importorskip("bpy")

# Blender's own properties of every operator and panel, not the add-on's.
BLENDER_OWN = {"rna_type", "name", "bl_idname", "bl_label", "bl_translation_context", "bl_description",
               "bl_undo_group", "macros", "is_popover", "bl_options"}
# The Model section's settings (editor/model/) and the landmark placement are reworked on the
# landmarks branch, which gives them their tooltips; nothing else may be left out.
ELSEWHERE = {"HyojoSceneSettings", "HYOJO_OT_snap_landmark", "HYOJO_OT_snap_landmark_menu"}
JARGON = re.compile(r"\beq\.|\bq\b|transfer vector|sigmoid coefficient", re.IGNORECASE)


def registered(addon):
    from hyojo import blender_classes
    return list(blender_classes._registered)


def rna_of(cls):
    """The class's RNA: an operator's through bpy.ops (its description is the docstring)."""
    if issubclass(cls, bpy.types.Operator):
        module, name = cls.bl_idname.split(".")
        return getattr(getattr(bpy.ops, module), name).get_rna_type()
    return cls.bl_rna


def test_every_operator_and_property_has_a_tooltip(addon):
    missing = []
    for cls in registered(addon):
        rna = rna_of(cls)
        if issubclass(cls, bpy.types.Operator) and not rna.description.strip():
            missing.append(cls.__name__)
        if issubclass(cls, bpy.types.Panel) or cls.__name__ in ELSEWHERE:
            continue
        for prop in rna.properties:
            if prop.identifier not in BLENDER_OWN and not prop.is_hidden and not prop.description.strip():
                missing.append("%s.%s" % (cls.__name__, prop.identifier))
    assert not missing, "no tooltip: " + ", ".join(missing)


def test_labels_and_tooltips_use_an_artists_words(addon):
    found = []
    for cls in registered(addon):
        if cls.__name__ in ELSEWHERE:
            continue
        rna = rna_of(cls)
        texts = [(cls.__name__, getattr(cls, "bl_label", "")), (cls.__name__, rna.description)]
        texts += [("%s.%s" % (cls.__name__, p.identifier), t) for p in rna.properties
                  if p.identifier not in BLENDER_OWN for t in (p.name, p.description)]
        found += ["%s: %r" % (where, text) for where, text in texts if text and JARGON.search(text)]
    assert not found, found
