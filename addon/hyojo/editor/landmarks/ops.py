"""Landmark operators: Auto Place, Add Landmarks (rough, by the bounding box), Snap to Surface, one
landmark onto the selected vertex, Save Landmarks (an imported database mesh's, back to its file); and
the handler that mirrors a moved landmark onto its twin (or holds a landmark of the face's middle on
its plane)."""
import os

import bpy
import numpy as np

from ... import api
from ...blender import mesh_arrays
from ...api.landmarks import LANDMARK_SIZE
from ...blender.landmarks import (WARNING_PROPERTY, add_landmark_empty, landmark_empties, landmark_name,
                                  landmarks_from_empties, mirrored, moved_since_placed, on_mirror_plane,
                                  remember_place)
from ...core.fit.face_fit import similarity_fit
from ...core.fit.landmark_names import MIDLINE, PLACED_LANDMARKS, TWINS
from ...core.model.database import read_landmarks_json, write_landmarks_json
from ..common import FaceOperator, ObjectModeFaceOperator, Progress, report_failure
from ..database.ops import LANDMARKS_FILE, SOURCE


class HYOJO_OT_auto_landmarks(ObjectModeFaceOperator):
    """Find the face on the active mesh (any orientation, size and topology) and place the landmarks on it"""
    bl_idname = "hyojo.auto_landmarks"
    bl_label = "Auto Place"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        obj = context.active_object
        progress = Progress(context, "Hyojo: placing landmarks")
        try:
            found = api.auto_place_landmarks(obj, context.scene, progress=progress)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        finally:
            progress.end()
        if found.warning:
            self.report({"WARNING"}, found.warning)
        else:
            self.report({"INFO"}, "Landmarks placed (the template bent %.1f mm to fit)" % found.bend_mm)
        return {"FINISHED"}


class HYOJO_OT_add_landmarks(ObjectModeFaceOperator):
    """Add landmark empties roughly placed by the mesh's bounding box, for the artist to move onto the face"""
    bl_idname = "hyojo.add_landmarks"
    bl_label = "Add by Hand"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        obj = context.active_object
        try:
            model = api.load_model(context.scene.hyojo.model_path)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        target = mesh_arrays.vertex_positions(obj.data)
        s, r, t = _bounding_box_fit(model.template_vertices, target)
        existing = set(landmarks_from_empties(obj))
        collection = obj.users_collection[0] if obj.users_collection else context.scene.collection
        size = LANDMARK_SIZE * float(np.linalg.norm(target.max(axis=0) - target.min(axis=0)))
        for name in PLACED_LANDMARKS:
            if name in model.landmarks and name not in existing:
                remember_place(add_landmark_empty(obj, name, s * r @ np.array(model.landmarks[name]) + t, size,
                                                  [collection]))
        return {"FINISHED"}


def _bounding_box_fit(source, target):
    """Rough placement, for the artist to refine: the similarity (s, R, t) that takes three corners
    of the source's bounding box onto the same corners of the target's."""
    def corners(points):
        lo, hi = points.min(axis=0), points.max(axis=0)
        return np.array([lo, hi, [lo[0], hi[1], lo[2]]])
    return similarity_fit(corners(source), corners(target))


class HYOJO_OT_snap_landmarks(ObjectModeFaceOperator):
    """Move every landmark onto the closest point of the mesh's surface (pupils over open eye sockets between their eye corners)"""
    bl_idname = "hyojo.snap_landmarks"
    bl_label = "Snap to Surface"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        try:
            count = api.snap_landmarks_to_surface(context.active_object)
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        self.report({"INFO"}, "%d landmarks on the surface" % count)
        return {"FINISHED"}


class HYOJO_OT_snap_landmark(bpy.types.Operator):
    """Move a landmark empty onto the selected vertex of its mesh"""
    bl_idname = "hyojo.snap_landmark"
    bl_label = "Place on Selected Vertex"
    bl_options = {"REGISTER", "UNDO"}
    landmark: bpy.props.StringProperty(name="Landmark", description="The landmark to move")

    def execute(self, context):
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            self.report({"ERROR"}, "Select the face mesh with one vertex selected")
            return {"CANCELLED"}
        if obj.mode == "EDIT":
            obj.update_from_editmode()
        selected = np.empty(len(obj.data.vertices), bool)
        obj.data.vertices.foreach_get("select", selected)
        index = np.flatnonzero(selected)
        if len(index) != 1:
            self.report({"ERROR"}, "Select exactly one vertex (%d are selected)" % len(index))
            return {"CANCELLED"}
        empty = landmark_empties(obj).get(self.landmark)
        if empty is None:
            self.report({"ERROR"}, "No landmark %r on %s; add landmarks first" % (self.landmark, obj.name))
            return {"CANCELLED"}
        empty.matrix_world.translation = obj.matrix_world @ obj.data.vertices[int(index[0])].co
        return {"FINISHED"}


@bpy.app.handlers.persistent
def mirror_moved_landmarks(scene, depsgraph):
    """After the artist moves a landmark, its twin goes to the mirrored place, or, for a landmark on
    the face's middle, it goes back onto the face's plane (unless its mesh's Mirror is off); a
    moved landmark also retires Auto Place's warning, since the artist checked."""
    moved = []
    for update in depsgraph.updates:
        empty = getattr(update.id, "original", None)
        if (update.is_updated_transform and isinstance(empty, bpy.types.Object) and landmark_name(empty)
                and empty.parent is not None and moved_since_placed(empty)):
            moved.append(empty)
    for empty in moved:
        face = empty.parent
        remember_place(empty)
        if WARNING_PROPERTY in face:
            del face[WARNING_PROPERTY]
        if not face.hyojo_landmarks.mirror:
            continue
        if landmark_name(empty) in MIDLINE:   # it has no twin: it stays on the face's plane
            target = on_mirror_plane(face, empty.matrix_world.translation)
            if target is not None:
                empty.matrix_world.translation = target
                remember_place(empty)
            continue
        twin = landmark_empties(face).get(TWINS.get(landmark_name(empty)))
        target = mirrored(face, empty.matrix_world.translation)
        if twin is not None and target is not None and twin not in moved:
            twin.matrix_world.translation = target
            remember_place(twin)


class HYOJO_OT_save_landmarks(FaceOperator):
    """Write the active object's landmark empties back to its landmarks file"""
    bl_idname = "hyojo.save_landmarks"
    bl_label = "Save Landmarks"

    def execute(self, context):
        obj = context.active_object
        points = landmarks_from_empties(obj)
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
