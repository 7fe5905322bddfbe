"""Database operators: list the folder's subjects, import its meshes with their landmarks as
movable empties (Save Landmarks, in the Landmarks section, writes them back)."""
import bpy

from ... import api
from ...blender import mesh_arrays
from ...blender.landmarks import add_landmark_empty
from ...core.expressions import ALL_EXPRESSIONS
from ...core.meshio import read_mesh
from ...core.model.database import landmarks_file_for, read_landmarks_json, scan_database_folder
from ..common import Progress, report_failure
from ..model.property_group import settings
from .property_group import MISSING, PRESENT

COLLECTION = "Hyojo Database"
SOURCE = "hyojo_source"            # object property: the mesh file it came from
# object property: its landmarks file (not "hyojo_landmarks": that name is the landmark settings)
LANDMARKS_FILE = "hyojo_landmarks_file"
# An imported landmark empty's size, as a share of its mesh's largest extent.
LANDMARK_SIZE = 0.006


iface_ = bpy.app.translations.pgettext_iface


class HYOJO_OT_scan_database(bpy.types.Operator):
    """List the subjects and expressions of the database folder"""
    bl_idname = "hyojo.scan_database"
    bl_label = "Scan Database"

    def execute(self, context):
        s = settings(context)
        try:
            subjects, files = scan_database_folder(api.bpy_path(s.database_dir))
        except Exception as error:  # noqa: BLE001 - reported to the user
            return report_failure(self, error)
        s.database_rows.clear()
        for subject in subjects:
            row = s.database_rows.add()
            row.name = subject
            row.present = "".join(PRESENT if (subject, e) in files else MISSING for e in ALL_EXPRESSIONS)
        self.report({"INFO"}, "%d subjects, %d meshes" % (len(subjects), len(files)))
        return {"FINISHED"}


def _child_collection(parent, name):
    child = parent.children.get(name) or bpy.data.collections.new(name)
    if child.name not in parent.children:
        parent.children.link(child)
    return child


def _import_mesh(root, subject, expression, path):
    """One database mesh as an object in the subject's collection, with its landmark empties."""
    mesh = read_mesh(path)
    name = "%s_%s" % (subject, expression)
    obj = bpy.data.objects.new(name, mesh_arrays.new_mesh(name, mesh.vertices, mesh.face_offsets,
                                                           mesh.face_indices, mesh.colors))
    _child_collection(root, subject).objects.link(obj)
    obj[SOURCE] = path
    lm_path = landmarks_file_for(path)
    if lm_path:
        obj[LANDMARKS_FILE] = lm_path
        points, _units = read_landmarks_json(lm_path)
        size = LANDMARK_SIZE * float((mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)).max())
        for landmark, p in points.items():
            add_landmark_empty(obj, landmark, p, size, obj.users_collection)
    return obj


class HYOJO_OT_import_database(bpy.types.Operator):
    """Import the database's meshes (all, or one subject) into a collection, with landmark empties; asks first"""
    bl_idname = "hyojo.import_database"
    bl_label = "Import Meshes"
    bl_options = {"REGISTER", "UNDO"}
    subject: bpy.props.StringProperty(name="Subject", description="Only this subject (empty: all)")

    def _meshes(self, context):
        """[(subject, expression)] to import, with {(subject, expression): path}."""
        subjects, files = scan_database_folder(api.bpy_path(settings(context).database_dir))
        keys = [(sub, e) for sub in subjects for e in ALL_EXPRESSIONS
                if (sub, e) in files and (not self.subject or sub == self.subject)]
        return keys, files

    def invoke(self, context, event):
        """A whole database can be thousands of objects: say how many, and offer one subject."""
        try:
            self._all = len(self._meshes(context)[0])
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        return context.window_manager.invoke_props_dialog(self, width=360)

    def draw(self, context):
        self.layout.prop(self, "subject")
        try:
            count = len(self._meshes(context)[0])
        except Exception:  # noqa: BLE001 - execute reports it
            count = 0
        self.layout.label(text=iface_("%d meshes will be imported (of %d)") % (count, getattr(self, "_all", count)))

    def execute(self, context):
        progress = Progress(context, "Hyojo: importing")
        try:
            keys, files = self._meshes(context)
            if not keys:
                self.report({"ERROR"}, "No meshes for subject %r" % self.subject)
                return {"CANCELLED"}
            root = _child_collection(context.scene.collection, COLLECTION)
            for k, (subject, expression) in enumerate(keys):
                obj = _import_mesh(root, subject, expression, files[(subject, expression)])
                progress((k + 1) / len(keys), obj.name)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        self.report({"INFO"}, "Imported %d meshes into '%s'" % (len(keys), COLLECTION))
        return {"FINISHED"}
