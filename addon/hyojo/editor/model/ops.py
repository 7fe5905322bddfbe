"""Model operators: build from the database, load, save a copy; the model reloads when a .blend opens."""
import os

import bpy
from bpy_extras.io_utils import ExportHelper, ImportHelper

from ... import api
from ...blender.paths import absolute_path, rebased
from ...core.errors import HyojoError
from ...core.expressions import ALL_EXPRESSIONS
from ..common import Progress, report_failure
from ..database.property_group import FAILED, REGISTERED
from .property_group import fill_summary, settings


class HYOJO_OT_build_model(bpy.types.Operator):
    """Build the expression model from the database and save it to the model file (asks where when the .blend is not saved, and before replacing a model)"""
    bl_idname = "hyojo.build_model"
    bl_label = "Build Model"
    filepath: bpy.props.StringProperty(subtype="FILE_PATH", options={"HIDDEN", "SKIP_SAVE"},
                                       description="Where the model goes (chosen in the file browser)")
    filter_glob: bpy.props.StringProperty(default="*.hyojo", options={"HIDDEN"})

    def invoke(self, context, event):
        path = absolute_path(settings(context).model_path)
        if path is None:
            # An unsaved .blend has no folder for '//face.hyojo': ask, never Blender's working folder.
            self.filepath = "face.hyojo"
            context.window_manager.fileselect_add(self)
            return {"RUNNING_MODAL"}
        if os.path.exists(path):
            return context.window_manager.invoke_props_dialog(self, width=420)
        return self.execute(context)

    def draw(self, context):
        path = absolute_path(settings(context).model_path) or ""
        self.layout.label(text="%s exists" % os.path.basename(path), icon="ERROR")
        self.layout.label(text="Build Model replaces it. OK to go on?")

    def execute(self, context):
        s = settings(context)
        if not s.database_dir:
            self.report({"ERROR"}, "Choose a database folder first")
            return {"CANCELLED"}
        if self.filepath:
            s.model_path = bpy.path.ensure_ext(self.filepath, ".hyojo")
        path = absolute_path(s.model_path)
        if path is None:
            self.report({"ERROR"}, "Save the .blend first (the model goes beside it) or choose an absolute model "
                                   "file path")
            return {"CANCELLED"}
        replaced = os.path.exists(path)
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
        s.model_path_absolute = path
        self.report({"INFO"}, "Model saved to %s%s" % (path, " (the previous model there was replaced)" if replaced else ""))
        return {"FINISHED"}


class _ModelFileBrowser:
    """The load and save operators' file browser shows .hyojo files only."""
    filename_ext = ".hyojo"
    filter_glob: bpy.props.StringProperty(default="*.hyojo", options={"HIDDEN"})


class HYOJO_OT_load_model(_ModelFileBrowser, bpy.types.Operator, ImportHelper):
    """Load a .hyojo model (also: locate a model that moved)"""
    bl_idname = "hyojo.load_model"
    bl_label = "Load Model"

    def execute(self, context):
        s = settings(context)
        try:
            model = api.load_model(self.filepath)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        s.model_path = self.filepath
        s.model_error = ""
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
def rebase_model_paths(_dummy=None):
    """After Save As elsewhere, a '//' model path is made relative to the new folder again."""
    for scene in bpy.data.scenes:
        s = scene.hyojo
        path = rebased(s.model_path, s.model_path_absolute, prefer_remembered=True)
        if path != s.model_path:
            s.model_path = path


@bpy.app.handlers.persistent
def reload_model_on_open(_dummy=None):
    """Reload the scene's model when a .blend opens, so sliders and keys work at once (a '//' path
    whose file is missing but whose original is still there is rebased onto it)."""
    for scene in bpy.data.scenes:
        s = scene.hyojo
        s.model_loaded = False
        path = rebased(s.model_path, s.model_path_absolute, prefer_remembered=False)
        if path != s.model_path:
            s.model_path = path
        path = api.bpy_path(s.model_path)
        if path and os.path.exists(path):
            try:
                fill_summary(s, api.load_model(path))
            except HyojoError as error:
                print("Hyojo: cannot reload %s: %s" % (path, error))
