"""Hyojo's Python API inside Blender; the operators call these same functions with the values
they read from the UI, so nothing here reads the add-on's settings.

    import hyojo.api as hy
    model = hy.load_model("/path/face.hyojo")
    names = hy.add_expression_shape_keys(bpy.context.object, model, strength=1.0, naming="vrm")
"""
from ..blender.landmarks import landmark_name, landmarks_from_empties
from ..blender.paths import bpy_path
from .face import (BINDING_PROPERTY, add_expression_shape_keys, binding_of, fit_face, register_face,
                   update_expression_key, write_expression_keys)
from .export import export_gltf
from .landmarks import auto_place_landmarks, landmark_warning, snap_landmarks_to_surface
from .model import build_model, load_model
from .render import (add_face_parts, clip_frames, contact_sheet_tiles, parts_missing_reason, render_clip,
                     render_contact_sheet, setup_render, start_render_clip, start_render_contact_sheet)
from .speech import (add_mora_markers, animate_espeak, animate_expression, animate_lab, animate_recording,
                     animate_script, animate_text, animate_timeline, animate_voicevox, bake_shapes, next_start_frame)

__all__ = ["BINDING_PROPERTY", "add_expression_shape_keys", "add_face_parts", "add_mora_markers", "animate_espeak", "animate_expression",
           "animate_lab", "animate_recording", "animate_script", "animate_text", "animate_timeline",
           "animate_voicevox", "auto_place_landmarks", "bake_shapes", "binding_of", "bpy_path", "build_model",
           "clip_frames", "contact_sheet_tiles", "export_gltf", "fit_face", "landmark_name", "landmark_warning",
           "landmarks_from_empties", "load_model", "next_start_frame", "parts_missing_reason", "register_face",
           "render_clip", "render_contact_sheet", "setup_render", "snap_landmarks_to_surface", "start_render_clip",
           "start_render_contact_sheet",
           "update_expression_key", "write_expression_keys"]
