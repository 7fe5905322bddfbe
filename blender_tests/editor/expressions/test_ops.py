"""The Expressions operators: keys under each naming preset."""
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import face_object  # noqa: E402
from hyojo.core.naming import BLINK_NAMES, PRESETS  # noqa: E402


@pytest.mark.parametrize("preset", ["hyojo", "vrm", "mmd"])
def test_naming_presets(scene, mesh_db, preset):
    obj = face_object(mesh_db)
    obj.hyojo.naming = preset
    assert bpy.ops.hyojo.add_expression_keys() == {"FINISHED"}
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    assert names == ["Basis"] + list(PRESETS[preset].values()) + [BLINK_NAMES[preset]]


def test_add_landmarks_roughly_in_place_and_only_once(scene, mesh_db, mesh_db_dir):
    """Add Landmarks puts the template's landmarks onto the mesh by its bounding box (close enough
    for the artist to refine), and a second click adds none twice."""
    import os

    import numpy as np
    from blender_scene import HELD_OUT
    from hyojo.blender.landmarks import landmarks_from_empties
    from hyojo.core.model.database import read_landmarks_json
    obj = face_object(mesh_db)
    assert bpy.ops.hyojo.add_landmarks() == {"FINISHED"}
    placed = landmarks_from_empties(obj)
    assert {"pupil_right", "pupil_left", "glabella", "subnasale", "lm30", "lm08"} <= set(placed)
    truth, _ = read_landmarks_json(os.path.join(mesh_db_dir, HELD_OUT, "neutral.landmarks.json"))
    vertices = np.array([v.co for v in obj.data.vertices])
    diagonal = np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0))
    errors = {n: float(np.linalg.norm(np.array(p) - truth[n])) / diagonal for n, p in placed.items()}
    assert max(errors.values()) < 0.1, errors
    children = len(obj.children)
    assert bpy.ops.hyojo.add_landmarks() == {"FINISHED"}
    assert len(obj.children) == children


def test_remove_hyojo_keys_takes_the_speech_strips_along(scene, model_path, mesh_db):
    import hyojo.api as api
    from hyojo.blender import speech_keys
    obj = face_object(mesh_db)
    api.add_expression_shape_keys(obj, api.load_model(model_path))
    api.animate_text(obj, "あいうえお", start_frame=10)
    assert bpy.ops.hyojo.remove_expression_keys() == {"FINISHED"}
    assert not speech_keys.utterance_strips(obj.data.shape_keys)
    assert not [a for a in bpy.data.actions if speech_keys.UTTERANCE_TAG in a]
