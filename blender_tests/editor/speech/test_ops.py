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
