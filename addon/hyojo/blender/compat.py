"""Where Blender's Python API changed between 3.4 and 5.x, in one place: each function asks the
running Blender which form it has (an attribute, an enum item, an operator property), never its
version number, and says which change it follows. Tested in blender_tests/blender/test_compat.py
on the Blender at hand."""
import bpy

from ..core.errors import HyojoError


def key_action(name):
    """A new, empty Action for a Key datablock's channels. Before Blender 4.4 an Action had one ID
    type (id_root), which must be KEY to be placed on a Key's NLA; 4.4's layered Actions (with
    slots) take it from the slot instead: ask which kind this Blender makes."""
    action = bpy.data.actions.new(name)
    if not hasattr(action, "slots"):
        action.id_root = "KEY"
    return action


def action_fcurves(action):
    """The F-curve collection to key into. Blender 5.0 dropped the legacy Action.fcurves (4.4-4.5
    keep it as a view of the first slot's channels); there they live in a keyframe strip's
    channelbag for a KEY slot."""
    if hasattr(action, "fcurves"):
        return action.fcurves
    slot = action.slots[0] if len(action.slots) else action.slots.new("KEY", "Hyojo")
    layer = action.layers[0] if len(action.layers) else action.layers.new("Hyojo")
    strip = layer.strips[0] if len(layer.strips) else layer.strips.new(type="KEYFRAME")
    return strip.channelbag(slot, ensure=True).fcurves


def sequencer_strips(editor, nested=False):
    """The sequence editor's strips (with those inside meta strips when `nested`). Blender 5.0
    renamed `sequences` and `sequences_all` to `strips` and `strips_all`; ask which it has."""
    name = "strips" if hasattr(editor, "strips") else "sequences"
    return getattr(editor, name + "_all" if nested else name)


# EEVEE's engine id is BLENDER_EEVEE up to 4.1, BLENDER_EEVEE_NEXT in 4.2-4.5 and BLENDER_EEVEE
# again from 5.0: ask Blender which it takes rather than guess from the version number.
EEVEE_ENGINE_IDS = ("BLENDER_EEVEE_NEXT", "BLENDER_EEVEE")


def use_eevee(scene):
    """Makes EEVEE the scene's engine, under this Blender's id for it."""
    for engine_id in EEVEE_ENGINE_IDS:
        try:
            scene.render.engine = engine_id
            return
        except TypeError:  # not an engine of this Blender
            continue
    raise HyojoError("this Blender has no EEVEE engine (tried %s): render with Cycles or Workbench"
                     % ", ".join(EEVEE_ENGINE_IDS))


def operator_options(operator, wanted):
    """The keyword arguments of `wanted` that this Blender's `operator` (e.g. bpy.ops.export_scene.gltf)
    takes: properties it lacks, and enum values it does not offer, are left out, since exporters
    rename and replace their options between releases."""
    properties = operator.get_rna_type().properties
    return {name: value for name, value in wanted.items() if name in properties and
            (properties[name].type != "ENUM" or value in properties[name].enum_items.keys())}
