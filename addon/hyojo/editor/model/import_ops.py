"""Importing database meshes into the scene with their landmarks as movable empties, and saving
moved landmarks back to their files."""
import os

import bpy
from mathutils import Vector

from ... import api
from ...blender import mesh_arrays
from ...core.model.database import landmarks_file_for, read_landmarks_json, scan_database_folder, write_landmarks_json
from ...core.expressions import ALL_EXPRESSIONS
from ...core.meshio import read_mesh
from ..common import Progress, report_failure
from .property_group import settings

COLLECTION = "Hyojo Database"
SOURCE = "hyojo_source"            # object property: the mesh file it came from
LANDMARKS_FILE = "hyojo_landmarks"  # object property: its landmarks file
LANDMARK_PREFIX = "hyojo_lm:"


def add_landmark_empties(obj, points, size):
    for name, p in points.items():
        empty = bpy.data.objects.new(LANDMARK_PREFIX + name, None)
        empty["hyojo_landmark"] = name
        empty.empty_display_type = "SPHERE"
        empty.empty_display_size = size
        empty.parent = obj
        empty.location = Vector(p)
        for collection in obj.users_collection:
            collection.objects.link(empty)


class HYOJO_OT_import_database(bpy.types.Operator):
    """Import the database's meshes (all, or one subject) into a collection, with landmark empties"""
    bl_idname = "hyojo.import_database"
    bl_label = "Import Meshes"
    bl_options = {"REGISTER", "UNDO"}
    subject: bpy.props.StringProperty(name="Subject", description="Only this subject (empty: all)")

    def execute(self, context):
        s = settings(context)
        progress = Progress(context, "Hyojo: importing")
        try:
            subjects, files = scan_database_folder(api.bpy_path(s.database_dir))
            keys = [(sub, e) for sub in subjects for e in ALL_EXPRESSIONS
                    if (sub, e) in files and (not self.subject or sub == self.subject)]
            if not keys:
                self.report({"ERROR"}, "No meshes for subject %r" % self.subject)
                return {"CANCELLED"}
            root = bpy.data.collections.get(COLLECTION) or bpy.data.collections.new(COLLECTION)
            if root.name not in context.scene.collection.children:
                context.scene.collection.children.link(root)
            for k, (subject, expression) in enumerate(keys):
                path = files[(subject, expression)]
                mesh = read_mesh(path)
                name = "%s_%s" % (subject, expression)
                obj = bpy.data.objects.new(name, mesh_arrays.new_mesh(name, mesh.vertices, mesh.face_offsets,
                                                                       mesh.face_indices, mesh.colors))
                sub = root.children.get(subject) or bpy.data.collections.new(subject)
                if sub.name not in root.children:
                    root.children.link(sub)
                sub.objects.link(obj)
                obj[SOURCE] = path
                lm_path = landmarks_file_for(path)
                if lm_path:
                    obj[LANDMARKS_FILE] = lm_path
                    points, _units = read_landmarks_json(lm_path)
                    extent = float((mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)).max())
                    add_landmark_empties(obj, points, 0.006 * extent)
                progress((k + 1) / len(keys), name)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        self.report({"INFO"}, "Imported %d meshes into '%s'" % (len(keys), COLLECTION))
        return {"FINISHED"}


class HYOJO_OT_save_landmarks(bpy.types.Operator):
    """Write the active object's landmark empties back to its landmarks file"""
    bl_idname = "hyojo.save_landmarks"
    bl_label = "Save Landmarks"

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def execute(self, context):
        obj = context.active_object
        points = api.landmarks_from_empties(obj)
        if not points:
            self.report({"ERROR"}, "%s has no landmark empties" % obj.name)
            return {"CANCELLED"}
        path = obj.get(LANDMARKS_FILE) or (os.path.splitext(obj[SOURCE])[0] + ".landmarks.json"
                                             if SOURCE in obj else None)
        if not path:
            self.report({"ERROR"}, "%s was not imported from a database; nowhere to save" % obj.name)
            return {"CANCELLED"}
        try:
            units = read_landmarks_json(path)[1] if os.path.exists(path) else None
            write_landmarks_json(path, points, units)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        obj[LANDMARKS_FILE] = path
        self.report({"INFO"}, "Saved %d landmarks to %s" % (len(points), path))
        return {"FINISHED"}
