"""Expression operators: shape keys on the target face, landmarks to register other meshes."""
import bpy
import numpy as np

from ... import api
from ...blender import mesh_arrays, shape_keys, speech_keys
from ...blender.landmarks import add_landmark_empty, landmark_name, landmarks_from_empties
from ...core.fit.face_fit import FRAME_LANDMARKS, similarity_fit
from ..common import FaceOperator, Progress, report_failure
from .property_group import strengths

# The landmarks offered for placement on a character mesh: the paper's four frame points plus
# eye corners, nose tip, mouth corners, lip midpoints and chin (Multi-PIE numbering).
PLACED_LANDMARKS = FRAME_LANDMARKS + ("lm36", "lm39", "lm42", "lm45", "lm30", "lm48", "lm54", "lm51", "lm57", "lm08")


# A new landmark empty's size, as a share of the mesh's bounding-box diagonal.
LANDMARK_SIZE = 0.01


class _ObjectModeFaceOperator(FaceOperator):
    """Shape keys and landmarks are edited on the object, so these wait for Object Mode."""

    @classmethod
    def poll(cls, context):
        return super().poll(context) and context.mode == "OBJECT"


class HYOJO_OT_add_expression_keys(_ObjectModeFaceOperator):
    """Generate one shape key per expression on the active mesh (its Basis is the neutral face)"""
    bl_idname = "hyojo.add_expression_keys"
    bl_label = "Generate Expression Keys"
    bl_options = {"REGISTER", "UNDO"}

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


class HYOJO_OT_remove_expression_keys(_ObjectModeFaceOperator):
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


class HYOJO_OT_add_landmarks(_ObjectModeFaceOperator):
    """Add landmark empties to the active mesh, roughly placed, for the artist to move onto the face"""
    bl_idname = "hyojo.add_landmarks"
    bl_label = "Add Landmarks"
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
                add_landmark_empty(obj, name, s * r @ np.array(model.landmarks[name]) + t, size, [collection])
        return {"FINISHED"}


def _bounding_box_fit(source, target):
    """Rough placement, for the artist to refine: the similarity (s, R, t) that takes three corners
    of the source's bounding box onto the same corners of the target's."""
    def corners(points):
        lo, hi = points.min(axis=0), points.max(axis=0)
        return np.array([lo, hi, [lo[0], hi[1], lo[2]]])
    return similarity_fit(corners(source), corners(target))


class HYOJO_OT_snap_landmark(bpy.types.Operator):
    """Move a landmark empty onto the selected vertex of its mesh"""
    bl_idname = "hyojo.snap_landmark"
    bl_label = "Place on Selected Vertex"
    bl_options = {"REGISTER", "UNDO"}
    landmark: bpy.props.StringProperty(name="Landmark")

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
        empty = next((c for c in obj.children if landmark_name(c) == self.landmark), None)
        if empty is None:
            self.report({"ERROR"}, "No landmark %r on %s; add landmarks first" % (self.landmark, obj.name))
            return {"CANCELLED"}
        empty.matrix_world.translation = obj.matrix_world @ obj.data.vertices[int(index[0])].co
        return {"FINISHED"}
