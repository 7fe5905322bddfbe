"""Model operators: build from the database, load, save a copy; the model reloads when a .blend opens."""
import os

import bpy
from bpy_extras.io_utils import ExportHelper, ImportHelper

from ... import api
from ...core.errors import HyojoError
from ...core.expressions import ALL_EXPRESSIONS
from ..common import Progress, report_failure
from ..database.property_group import FAILED, REGISTERED
from .property_group import fill_summary, settings


class HYOJO_OT_build_model(bpy.types.Operator):
    """Build the expression model from the database and save it to the model file"""
    bl_idname = "hyojo.build_model"
    bl_label = "Build Model"

    def execute(self, context):
        s = settings(context)
        if not s.database_dir:
            self.report({"ERROR"}, "Choose a database folder first")
            return {"CANCELLED"}
        path = api.bpy_path(s.model_path)
        if not path or path.startswith("//"):
            self.report({"ERROR"}, "Save the .blend first or give an absolute model file path")
            return {"CANCELLED"}
        progress = Progress(context, "Hyojo: building model")
        rows = {row.name: row for row in s.database_rows}

        def on_scan(subject, expression, error):
            row = rows.get(subject)
            if row is not None:
                k = ALL_EXPRESSIONS.index(expression)
                row.present = row.present[:k] + (FAILED if error else REGISTERED) + row.present[k + 1:]

        try:
            model = api.build_model(s.database_dir, progress=progress, template=s.template_mesh or None,
                                    template_landmarks=s.template_landmarks or None, skip_failed=s.skip_failed,
                                    shape_prior=s.shape_prior or None, shape_prior_modes=s.shape_prior_modes or None,
                                    shape_prior_weight=s.shape_prior_weight,
                                    blendshapes=s.blendshapes or None,
                                    on_scan=on_scan, method=s.method, components=s.components,
                                    variance=s.variance, C=s.svm_c, gamma=s.svm_gamma, delta=s.delta)
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            model.save(path)
            model = api.load_model(path)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        fill_summary(s, model)
        self.report({"INFO"}, "Model saved to %s" % path)
        return {"FINISHED"}


class _ModelFileBrowser:
    """The load and save operators' file browser shows .hyojo files only."""
    filename_ext = ".hyojo"
    filter_glob: bpy.props.StringProperty(default="*.hyojo", options={"HIDDEN"})


class HYOJO_OT_load_model(_ModelFileBrowser, bpy.types.Operator, ImportHelper):
    """Load a .hyojo model"""
    bl_idname = "hyojo.load_model"
    bl_label = "Load Model"

    def execute(self, context):
        s = settings(context)
        try:
            model = api.load_model(self.filepath)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        s.model_path = self.filepath
        fill_summary(s, model)
        return {"FINISHED"}


class HYOJO_OT_save_model_as(_ModelFileBrowser, bpy.types.Operator, ExportHelper):
    """Save a copy of the current model"""
    bl_idname = "hyojo.save_model_as"
    bl_label = "Save Model As"

    def execute(self, context):
        s = settings(context)
        try:
            api.load_model(s.model_path).save(self.filepath)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        s.model_path = self.filepath
        return {"FINISHED"}


@bpy.app.handlers.persistent
def reload_model_on_open(_dummy=None):
    """Reload the scene's model when a .blend opens, so sliders and keys work at once."""
    for scene in bpy.data.scenes:
        s = scene.hyojo
        s.model_loaded = False
        path = api.bpy_path(s.model_path)
        if path and os.path.exists(path):
            try:
                fill_summary(s, api.load_model(path))
            except HyojoError as error:
                print("Hyojo: cannot reload %s: %s" % (path, error))
