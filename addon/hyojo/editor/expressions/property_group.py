"""Per-object expression settings: naming preset and one live strength slider per expression."""
import bpy

from ... import api
from ...core.expressions import LEARNT_EXPRESSIONS


def _update_strength(expression):
    """The slider's update: rewrite this expression's key with the scene's model at the new strength."""
    def update(self, context):
        obj = self.id_data
        try:
            model = api.load_model(context.scene.hyojo.model_path)
            api.update_expression_key(obj, model, expression, getattr(self, "strength_" + expression), self.naming)
        except Exception as error:  # noqa: BLE001 - a slider must never raise into the UI: the Model panel says it
            context.scene.hyojo.model_error = "The %s slider did nothing: %s" % (expression, error)
            print("Hyojo: strength update failed: %s" % error)
        else:
            if context.scene.hyojo.model_error:   # unchanged, no write: a drag is hundreds of moves
                context.scene.hyojo.model_error = ""
    return update


def _strength(expression):
    return bpy.props.FloatProperty(name=expression, default=1.0, soft_min=0.0, soft_max=3.0, min=-2.0, max=6.0,
                                   description="Strength of this expression on the face: 1 as the database's "
                                               "people make it, 0 the database's average face, above 1 stronger "
                                               "(the key updates while you drag)",
                                   update=_update_strength(expression))


_NAMING = bpy.props.EnumProperty(name="Names", default="hyojo", description="What the shape keys are called, "
                                 "so other add-ons (VRM, mmd_tools) drive them directly", items=[
    ("hyojo", "Hyojo", "a, i, u, e, o, smile_closed, smile_open"),
    ("vrm", "VRM", "aa, ih, ou, ee, oh, relaxed, happy (VRM add-on)"),
    ("mmd", "MMD", "あ, い, う, え, お, にやり, ワ (mmd_tools)")])


class HyojoObjectSettings(bpy.types.PropertyGroup):
    # One slider per expression, generated so the list follows LEARNT_EXPRESSIONS.
    __annotations__ = {"naming": _NAMING, **{"strength_" + e: _strength(e) for e in LEARNT_EXPRESSIONS}}


def strengths(obj):
    return {e: getattr(obj.hyojo, "strength_" + e) for e in LEARNT_EXPRESSIONS}
