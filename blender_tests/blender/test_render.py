"""hyojo.blender.render, materials and captions on a face in the face pack's topology: the camera
frames the face to at least 60% of the frame's height (front and three-quarter), the skin
scatters light, captions show the current word and mora legibly by keyed visibility, and a clip
reports each frame it renders."""
import numpy as np
import pytest

bpy = pytest.importorskip("bpy")


@pytest.fixture(scope="module")
def pack():
    from hyojo.core.face_pack import load_face_pack
    return load_face_pack()


@pytest.fixture(scope="module")
def speaking_face(keyed_face):
    import hyojo.api as api
    bpy.context.view_layer.objects.active = keyed_face
    result = api.animate_text(keyed_face, "あまい", start_frame=1)
    return keyed_face, result


def projected(scene, obj, points):
    """(x, y) in the camera's view (0..1 across the frame) of points in obj's coordinates."""
    from bpy_extras.object_utils import world_to_camera_view
    from mathutils import Vector
    bpy.context.view_layer.update()
    world = obj.matrix_world
    return np.array([tuple(world_to_camera_view(scene, scene.camera, world @ Vector(p)))[:2] for p in points])


@pytest.mark.parametrize("view", ["front", "three_quarter"])
def test_the_face_fills_at_least_60_percent_of_the_frame_height(speaking_face, pack, view):
    import hyojo.api as api
    from hyojo.blender.shape_keys import basis_positions
    face, _ = speaking_face
    scene = bpy.context.scene
    api.setup_render(scene, face, view=view, engine="WORKBENCH", resolution=(640, 480), samples=1, parts=False)
    basis = basis_positions(face)
    first, end = pack.regions["face"]
    chin = pack.landmarks(basis)["lm08"][1]
    region = basis[first:end]
    face_points = region[region[:, 1] >= chin][::7]  # hairline to chin (the face region goes on down the neck)
    xy = projected(scene, face, face_points)
    height = xy[:, 1].max() - xy[:, 1].min()
    assert height >= 0.6, (view, height)
    assert xy.min() > 0.0 and xy.max() < 1.0, "the face is cut by the frame"
    assert abs(xy[:, 0].mean() - 0.5) < 0.12, "the face is off the frame's middle"


def test_skin_scatters_light_on_this_blender(speaking_face):
    import hyojo.api as api
    face, _ = speaking_face
    api.setup_render(bpy.context.scene, face, engine="EEVEE", resolution=(64, 48), samples=1, parts=False)
    bsdf = next(n for n in face.data.materials[0].node_tree.nodes if n.type == "BSDF_PRINCIPLED")
    weight = bsdf.inputs.get("Subsurface Weight") or bsdf.inputs.get("Subsurface")
    assert weight.default_value > 0
    radius = np.array(bsdf.inputs["Subsurface Radius"].default_value)
    assert radius[0] > radius[1] > radius[2] > 0  # red goes furthest in skin


def test_the_lights_shadow_maps_start_far_from_the_light_but_before_the_face(speaking_face):
    """EEVEE Legacy's shadow maps lose depth precision with a clip start near the light (the
    default 5 cm): the nose's shadow then leaks a bright wedge onto the cheek. The rig starts them
    at a quarter of the way to the face, short of every vertex."""
    import hyojo.api as api
    from hyojo.blender.shape_keys import basis_positions
    face, _ = speaking_face
    api.setup_render(bpy.context.scene, face, engine="EEVEE", resolution=(64, 48), samples=1, parts=False)
    world = np.array(face.matrix_world)
    vertices = basis_positions(face) @ world[:3, :3].T + world[:3, 3]
    for name in ("key", "fill", "rim"):
        light = bpy.data.objects["Hyojo " + name]
        if not hasattr(light.data, "shadow_buffer_clip_start"):
            pytest.skip("this Blender's EEVEE has no shadow clip start")
        nearest = np.linalg.norm(vertices - np.array(light.location), axis=1).min()
        assert 0.15 * nearest < light.data.shadow_buffer_clip_start < nearest, name


def test_captions_show_the_current_word_and_mora_legibly(speaking_face, tmp_path):
    import hyojo.api as api
    from hyojo.blender.captions import COLLECTION, FONT_PATHS
    face, result = speaking_face
    scene = bpy.context.scene
    api.setup_render(scene, face, engine="WORKBENCH", resolution=(320, 240), samples=1, parts=False, captions=True)
    texts = [o for o in bpy.data.collections[COLLECTION].objects if o.type == "FONT"]
    assert sorted(o.data.body for o in texts) == sorted(["あまい"] + [kana for _, kana in result["mora_frames"]])
    assert texts[0].data.font.filepath in FONT_PATHS and texts[0].data.font.packed_file is not None
    for frame, kana in result["mora_frames"]:
        scene.frame_set(frame)
        shown = sorted(o.data.body for o in texts if not o.hide_render)
        assert shown == sorted(["あまい", kana]), (frame, shown)
        for obj in texts:
            if obj.hide_render:
                continue
            corners = projected(scene, obj, [c[:] for c in obj.bound_box])
            assert corners[:, 1].max() - corners[:, 1].min() >= 0.03, obj.data.body  # legible
            assert corners.min() >= 0 and corners.max() <= 1, obj.data.body
    scene.frame_set(result["end_frame"] + 5)
    assert all(o.hide_render for o in texts)
    # Keyed, not scripted: the visibility is an F-curve, so a saved .blend renders it as it is.
    assert all({c.data_path for c in o.animation_data.action.fcurves} == {"hide_render", "hide_viewport"}
               for o in texts)
    api.setup_render(scene, face, engine="WORKBENCH", resolution=(320, 240), samples=1, parts=False)
    assert COLLECTION not in bpy.data.collections


def test_a_clip_reports_every_frame_it_renders(speaking_face, tmp_path):
    import hyojo.api as api
    face, _ = speaking_face
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 3
    calls = []
    api.render_clip(scene, face, str(tmp_path / "clip.mp4"), progress=lambda done, total: calls.append((done, total)),
                    engine="WORKBENCH", resolution=(64, 48), samples=1, parts=False)
    total = calls[-1][1]
    assert calls == [(k, total) for k in range(0, total + 1)] and total > 3
    assert (tmp_path / "clip.mp4").stat().st_size > 1000
