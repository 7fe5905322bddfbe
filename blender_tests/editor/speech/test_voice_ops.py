"""The Animate operator's Voice choices espeak-ng and Recording, in real Blender: a sound strip at
the start frame and keys at the voice's times."""
import numpy as np
import pytest

bpy = pytest.importorskip("bpy")


@pytest.fixture
def face(keyed_face):
    return keyed_face


def sound_strips_at(frame):
    from hyojo.blender.speech_keys import sequencer_strips
    editor = bpy.context.scene.sequence_editor
    return [s for s in sequencer_strips(editor, nested=True) if s.type == "SOUND" and s.frame_start == frame] \
        if editor else []


def test_voice_choices_espeak_and_recording(face, tmp_path):
    from hyojo.blender.speech_keys import utterance_strips
    bpy.context.view_layer.objects.active = face
    s = bpy.context.scene.hyojo_speech
    s.source, s.text, s.start, s.start_frame, s.voice_rate = "ESPEAK", "ブラジル", "FRAME", 2000, 160
    s.audio_file = str(tmp_path / "brazil.wav")
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    assert (tmp_path / "brazil.wav").exists() and len(sound_strips_at(2000)) == 1
    first = min(strip.frame_start for _t, strip in utterance_strips(face.data.shape_keys)
                if strip.frame_start >= 2000)
    assert first == 2000
    # the same WAV as a recording of the same words: found where espeak-ng said them
    s.source, s.start_frame = "RECORDING", 2400
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    assert len(sound_strips_at(2400)) == 1
    # a recording with no text to find is refused with the reason, nothing new keyed
    s.text, s.start_frame = "しんかんせんのきっぷをかいました", 2800
    with pytest.raises(RuntimeError, match="brazil.wav: .* cannot be the same line"):
        bpy.ops.hyojo.animate_speech()
    assert not sound_strips_at(2800)
    s.source, s.audio_file = "TEXT", ""


def test_espeak_without_a_file_writes_beside_the_blend_or_in_temp(face):
    bpy.context.view_layer.objects.active = face
    s = bpy.context.scene.hyojo_speech
    s.source, s.text, s.start, s.start_frame, s.audio_file = "ESPEAK", "えいぞう", "FRAME", 3200, ""
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    (strip,) = sound_strips_at(3200)
    assert strip.sound.filepath.endswith("hyojo_voice_3200.wav")
    assert np.isfinite(strip.frame_final_duration) and strip.frame_final_duration > 10
    s.source = "TEXT"
