"""The Render operators: the preset set up on a face with speech, and a contact sheet of it."""
import pytest

bpy = pytest.importorskip("bpy")


@pytest.fixture
def face(keyed_face):
    return keyed_face


def test_render_section_sets_up_and_renders_a_contact_sheet(face, tmp_path):
    import hyojo.api as api
    bpy.context.view_layer.objects.active = face
    api.animate_text(face, "あい", start_frame=4000)
    s = bpy.context.scene.hyojo_render
    s.engine, s.resolution_x, s.resolution_y, s.samples = "WORKBENCH", 96, 72, 1
    s.sheet_path = str(tmp_path / "sheet.png")
    assert bpy.ops.hyojo.setup_render() == {"FINISHED"}
    assert bpy.context.scene.camera.name == "Hyojo camera"
    assert {"Hyojo key", "Hyojo fill", "Hyojo rim"} <= {o.name for o in bpy.data.objects}
    assert face.data.materials[0].name == "Hyojo skin"
    assert bpy.ops.hyojo.render_contact_sheet() == {"FINISHED"}
    assert (tmp_path / "sheet.png").stat().st_size > 1000
