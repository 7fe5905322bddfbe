"""Scene settings for the database and the model (stored in the .blend)."""
import bpy

from ...core.model.model import DEFAULT_VARIANCE


class HyojoDatabaseRow(bpy.types.PropertyGroup):
    # name: the subject id; present: one character per expression: 0 missing, 1 present,
    # R registered onto the template, F registration failed (see panel.py)
    present: bpy.props.StringProperty()


class HyojoSceneSettings(bpy.types.PropertyGroup):
    database_dir: bpy.props.StringProperty(name="Database", subtype="DIR_PATH",
                                           description="Folder with manifest.json or SUBJECT_EXPRESSION.obj|ply files")
    database_rows: bpy.props.CollectionProperty(type=HyojoDatabaseRow)
    template_mesh: bpy.props.StringProperty(name="Template", subtype="FILE_PATH",
                                            description="Raw scans are registered onto this mesh (empty: the scan "
                                                        "database's own template, if its manifest names one)")
    template_landmarks: bpy.props.StringProperty(name="Template Landmarks", subtype="FILE_PATH")
    shape_prior: bpy.props.StringProperty(name="Shape Prior", subtype="FILE_PATH",
                                          description="Optional .npz of identity modes in the template's topology "
                                                      "(e.g. ICT-FaceKit's), fitted to each neutral scan first: less "
                                                      "sliding on the neck, cheeks and forehead")
    shape_prior_modes: bpy.props.IntProperty(name="Prior Modes", default=0, min=0,
                                             description="Use the prior's first N modes; 0 uses all")
    shape_prior_weight: bpy.props.FloatProperty(name="Prior Weight", default=1.0, min=0.001, soft_max=10.0,
                                                description="How tightly the prior's weights are held to their "
                                                            "spread; lower (e.g. 0.1) lets a model that spans "
                                                            "your subjects follow the scan more closely")
    blendshapes: bpy.props.StringProperty(name="Blendshapes", subtype="FILE_PATH",
                                          description="Optional .npz of the template's expression blendshapes "
                                                      "(e.g. ICT-FaceKit's 53), fitted on each subject's neutral "
                                                      "before its expressions are tracked: truer lip, jaw and "
                                                      "cheek motion")
    skip_failed: bpy.props.BoolProperty(name="Skip Failed Scans", default=False,
                                        description="Build from the scans that registered instead of stopping")
    model_path: bpy.props.StringProperty(name="Model File", subtype="FILE_PATH", default="//face.hyojo",
                                         description="The .hyojo model; it is reloaded when the .blend opens")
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
