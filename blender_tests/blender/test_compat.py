"""hyojo.blender.compat on the Blender at hand: whichever branch of each shim this Blender takes,
what it makes must work (an Action a Key's NLA plays, strips the sequencer lists, EEVEE set, only
options the exporter has)."""
import pytest

bpy = pytest.importorskip("bpy")

from hyojo.blender import compat  # noqa: E402
from hyojo.blender.speech_keys import write_linear_keys  # noqa: E402


@pytest.fixture
def keyed_cube():
    bpy.ops.wm.read_homefile(use_empty=True)
    obj = bpy.data.objects.new("cube", bpy.data.meshes.new("cube"))
    obj.data.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
    bpy.context.scene.collection.objects.link(obj)
    obj.shape_key_add(name="Basis")
    obj.shape_key_add(name="aa")
    return obj


def test_key_action_plays_on_a_key_nla_strip(keyed_cube):
    action = compat.key_action("test")
    assert hasattr(action, "slots") or action.id_root == "KEY"
    write_linear_keys(compat.action_fcurves(action), "aa", [0, 10], [0.0, 1.0])
    key = keyed_cube.data.shape_keys
    track = key.animation_data_create().nla_tracks.new()
    track.strips.new("test", 5, action)
    scene = bpy.context.scene
    for frame, weight in ((5, 0.0), (10, 0.5), (15, 1.0)):
        scene.frame_set(frame)
        assert key.key_blocks["aa"].value == pytest.approx(weight, abs=1e-6)
    assert [fc.data_path for fc in compat.action_fcurves(action)] == ['key_blocks["aa"].value']


def test_sequencer_strips_lists_what_was_added():
    bpy.ops.wm.read_homefile(use_empty=True)
    editor = bpy.context.scene.sequence_editor_create()
    compat.sequencer_strips(editor).new_effect("colour", "COLOR", channel=1, frame_start=1, frame_end=10)
    assert [s.name for s in compat.sequencer_strips(editor)] == ["colour"]
    assert [s.name for s in compat.sequencer_strips(editor, nested=True)] == ["colour"]


def test_use_eevee_sets_this_blenders_eevee():
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    compat.use_eevee(scene)
    assert scene.render.engine in compat.EEVEE_ENGINE_IDS


def test_operator_options_keeps_only_what_the_exporter_has():
    options = compat.operator_options(bpy.ops.export_scene.gltf, {
        "export_format": "GLB", "export_morph": True, "no_such_option": 1, "export_image_format": "NO_SUCH_FORMAT"})
    assert options == {"export_format": "GLB", "export_morph": True}
