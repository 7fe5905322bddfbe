"""Timeline markers per mora (Animate > Mora Markers, off by default): one per spoken mora, named by
its kana at its first frame; animating over the utterance replaces them, Remove Hyojo Keys removes
them, and the user's own markers (even one named like a mora) stay where they are."""
import pytest

bpy = pytest.importorskip("bpy")

from blender_scene import keyed_sphere  # noqa: E402


def markers(scene):
    return sorted((m.frame, m.name) for m in scene.timeline_markers)


@pytest.fixture
def face(addon):
    obj = keyed_sphere()
    scene = bpy.context.scene
    scene.timeline_markers.new("my cut", frame=3)
    scene.timeline_markers.new("ア", frame=400)  # the user's, named like a mora
    return obj


def test_markers_name_each_mora_at_its_first_frame_and_go_with_their_utterance(face):
    import hyojo.api as api
    scene = bpy.context.scene
    mine = markers(scene)
    result = api.animate_text(face, "あいう", start_frame=10, spelling=True)  # as written
    assert api.add_mora_markers(scene, result) == 3
    ours = sorted(set(markers(scene)) - set(mine))
    assert [name for _frame, name in ours] == ["ア", "イ", "ウ"]
    frames = [frame for frame, _name in ours]
    assert frames == sorted(frames) and 10 <= frames[0] < frames[-1] <= result["end_frame"]
    # each at its mora's first frame, before (or at) the frame its mouth shape is due
    due = {kana: frame for frame, kana in result["mora_frames"]}
    assert all(frame <= due[name] for frame, name in ours)

    again = api.animate_text(face, "かき", start_frame=10, spelling=True)  # over the same frames: replaces the utterance
    api.add_mora_markers(scene, again)
    assert sorted(name for _f, name in set(markers(scene)) - set(mine)) == ["カ", "キ"]

    assert bpy.ops.hyojo.remove_expression_keys() == {"FINISHED"}
    assert markers(scene) == mine


def test_the_animate_checkbox_is_off_by_default_and_adds_them_when_on(face):
    scene = bpy.context.scene
    s = scene.hyojo_speech
    mine = markers(scene)
    s.source, s.text, s.start, s.start_frame = "TEXT", "あお", "FRAME", 20
    assert not s.markers
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}
    assert markers(scene) == mine
    s.markers = True
    assert bpy.ops.hyojo.animate_speech() == {"FINISHED"}  # the same frame: replaces the utterance
    assert sorted(name for _f, name in set(markers(scene)) - set(mine)) == ["ア", "オ"]
    assert len(scene.timeline_markers) == len(mine) + 2
