"""The Database section's settings: one row per subject, and the folder and registration options
(a mixin of the scene settings, so they stay where old .blend files keep them: scene.hyojo)."""
import bpy

# A row's `present`: one character per expression (ALL_EXPRESSIONS order).
MISSING, PRESENT, REGISTERED, FAILED = "0", "1", "R", "F"


class HyojoDatabaseRow(bpy.types.PropertyGroup):
    # name: the subject id; present: MISSING, PRESENT, REGISTERED onto the template or FAILED per expression
    present: bpy.props.StringProperty(description="The subject's expressions found in the folder")


class DatabaseSettings:
    """Where the database is and how raw scans are registered onto the template."""
    database_dir: bpy.props.StringProperty(name="Database", subtype="DIR_PATH",
                                           description="Folder with manifest.json or SUBJECT_EXPRESSION.obj|ply files")
    database_rows: bpy.props.CollectionProperty(type=HyojoDatabaseRow)
    template_mesh: bpy.props.StringProperty(name="Template", subtype="FILE_PATH",
                                            description="Raw scans are registered onto this mesh (empty: the built-in "
                                                        "face pack's, with its shape prior and blendshapes)")
    template_landmarks: bpy.props.StringProperty(name="Template Landmarks", subtype="FILE_PATH",
                                                 description="The template's landmarks (JSON, .pp or CSV), with a "
                                                             "template of your own")
    shape_prior: bpy.props.StringProperty(name="Shape Prior", subtype="FILE_PATH",
                                          description="Optional .npz of identity modes in the template's topology "
                                                      "(e.g. ICT-FaceKit's), fitted to each neutral scan first: less "
                                                      "sliding on the neck, cheeks and forehead (empty: the face pack's "
                                                      "with its template; none: no prior)")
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
                                                      "cheek motion (empty: the face pack's with its template; none: "
                                                      "none)")
    skip_failed: bpy.props.BoolProperty(name="Skip Failed Scans", default=False,
                                        description="Build from the scans that registered instead of stopping")
