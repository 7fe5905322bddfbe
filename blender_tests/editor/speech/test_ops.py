"""The Animate operator: As Spelled reaches the reading, and reading warnings stay for the panel."""
import pytest

bpy = pytest.importorskip("bpy")


@pytest.fixture
def face(keyed_face):
    return keyed_face


def test_animate_keeps_reading_warnings_for_the_panel(face):
    bpy.context.view_layer.objects.active = face
    s = bpy.context.scene.hyojo_speech
    s.source, s.text, s.start_frame, s.spelling = "TEXT", "去々年", 5000, False
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    assert "'去々' at position 0" in s.reading_warnings
    s.text, s.spelling = "映像", True
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    assert s.reading_warnings == ""  # cleared by the next run


def test_animate_starts_after_the_last_utterance_and_keys_editably(face):
    from hyojo.blender import speech_keys
    bpy.context.view_layer.objects.active = face
    s = bpy.context.scene.hyojo_speech
    s.source, s.text, s.start, s.start_frame, s.baked = "TEXT", "あめ", "FRAME", 7000, False
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    key = face.data.shape_keys
    end = speech_keys.utterance_range(key)[1]
    s.start = "AFTER_LAST"
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    starts = sorted(u["start_frame"] for u in speech_keys.spoken_utterances(key))
    assert starts[-1] == end + 1 + 12   # half a second at 24 fps after the last
    strip = next(st for _t, st in speech_keys.utterance_strips(key) if st.frame_start == starts[-1])
    editable, name = sum(len(fc.keyframe_points) for fc in strip.action.fcurves), strip.name
    s.start, s.start_frame, s.baked = "FRAME", starts[-1], True
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    strip = next(st for _t, st in speech_keys.utterance_strips(key) if st.frame_start == starts[-1])
    assert strip.name == name and sum(len(fc.keyframe_points) for fc in strip.action.fcurves) > 2 * editable
