"""Scene settings for the database and the model (stored in the .blend as scene.hyojo)."""
import bpy

from ...core.model.model import DEFAULT_VARIANCE
from ..database.property_group import DatabaseSettings


def _remember_absolute(self, context):
    """Keeps the file a model path names, so the path can be rebased when the .blend moves."""
    from ...blender.paths import absolute_path
    self.model_path_absolute = absolute_path(self.model_path) or ""


class HyojoSceneSettings(DatabaseSettings, bpy.types.PropertyGroup):
    model_path: bpy.props.StringProperty(name="Model File", subtype="FILE_PATH", default="//face.hyojo",
                                         update=_remember_absolute,
                                         description="The .hyojo model; it is reloaded when the .blend opens "
                                                     "(// is the .blend's folder: save the .blend first)")
    # The absolute file model_path named when it was set (relative paths are rebased onto it).
    model_path_absolute: bpy.props.StringProperty(options={"HIDDEN"})
    # The last error of the live strength sliders, shown in the Model panel until the next success.
    model_error: bpy.props.StringProperty(options={"HIDDEN"})
    method: bpy.props.EnumProperty(name="Method", default="rbf", items=[
        ("rbf", "SVM RBF", "Transfer vectors follow the gradient of an RBF-kernel SVM (curved paths)"),
        ("linear", "SVM Linear", "Transfer vectors are the weights of a linear SVM"),
        ("lda", "LDA", "Fisher linear discriminant, for comparison")])
    components: bpy.props.IntProperty(name="Components", default=0, min=0,
                                      description="PCA components; 0 chooses them by explained variance")
    variance: bpy.props.FloatProperty(name="Variance", default=DEFAULT_VARIANCE, min=0.5, max=1.0,
                                      description="Explained variance that chooses the number of components")
    svm_c: bpy.props.FloatProperty(name="C", default=0.0, min=0.0, description="SVM C; 0 = cross-validated")
    svm_gamma: bpy.props.FloatProperty(name="Gamma", default=0.0, min=0.0, description="RBF gamma; 0 = cross-validated")
    delta: bpy.props.FloatProperty(name="Delta", default=0.0, min=0.0,
                                   description="Length of one unit of strength in PCA space; 0 = each expression's spread")
    show_advanced: bpy.props.BoolProperty(name="Advanced", default=False)
    # Summary of the loaded model (filled when it is built or loaded).
    model_loaded: bpy.props.BoolProperty()
    model_subjects: bpy.props.IntProperty()
    model_components: bpy.props.IntProperty()
    model_explained: bpy.props.FloatProperty()
    model_accuracy: bpy.props.FloatProperty()
    model_method: bpy.props.StringProperty()


def settings(context):
    return context.scene.hyojo


def fill_summary(scene_settings, model):
    info = model.info()
    scene_settings.model_loaded = True
    scene_settings.model_subjects = len(info["subjects"])
    scene_settings.model_components = info["components"]
    scene_settings.model_explained = info["explained_variance"]
    scene_settings.model_accuracy = info["classifier"]["cv_accuracy"]
    scene_settings.model_method = info["method"]
