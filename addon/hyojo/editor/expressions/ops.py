"""Expression operators: shape keys on the target face."""
from ... import api
from ...blender import shape_keys, speech_keys
from ..common import ObjectModeFaceOperator, Progress, report_failure
from .property_group import strengths


class HYOJO_OT_add_expression_keys(ObjectModeFaceOperator):
    """Generate one shape key per expression on the active mesh (its Basis is the neutral face)"""
    bl_idname = "hyojo.add_expression_keys"
    bl_label = "Generate Expression Keys"
    bl_options = {"REGISTER", "UNDO"}

    def invoke(self, context, event):
        # A doubtful automatic fit is said before any key is written; the artist may go on.
        warning = api.landmark_warning(context.active_object)
        if warning:
            self.report({"WARNING"}, warning)
            return context.window_manager.invoke_confirm(self, event)
        return self.execute(context)

    def execute(self, context):
        obj = context.active_object
        progress = Progress(context, "Hyojo: fitting the face")
        try:
            model = api.load_model(context.scene.hyojo.model_path)
            names = api.add_expression_shape_keys(obj, model, naming=obj.hyojo.naming, strengths=strengths(obj),
                                                  progress=progress)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        self.report({"INFO"}, "Shape keys: " + ", ".join(names))
        return {"FINISHED"}


class HYOJO_OT_remove_expression_keys(ObjectModeFaceOperator):
    """Remove the shape keys Hyojo made and the speech strips that key them (the object's other keys stay)"""
    bl_idname = "hyojo.remove_expression_keys"
    bl_label = "Remove Hyojo Keys"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        obj = context.active_object
        strips = speech_keys.remove_speech(obj.data.shape_keys)
        count = shape_keys.remove_keys(obj)
        self.report({"INFO"}, "Removed %d keys and %d speech strips" % (count, strips))
        return {"FINISHED"}
