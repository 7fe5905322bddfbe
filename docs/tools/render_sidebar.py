"""The sidebar's pictures for docs/addon.md, taken in a real Blender window (run under Xvfb):
* without --face: the Animate and Render panels at Blender's default sidebar width, in English and
  Japanese (sidebar_en_US.png, sidebar_ja_JP.png, cropped to the sidebar; images/sidebar_animate_render.png
  is the two side by side, cut to the two panels; a window 1950 pixels tall shows them whole);
* with --face and --model: the whole window, a face of the face pack (e.g. bin/hyojo sample-db's
  new face) with the model's keys, its eyes and teeth and the open smile at 1, next to the sidebar
  with the model loaded (addon_sidebar.png).

xvfb-run -a -s "-screen 0 1700x1500x24" blender -p 0 0 1600 1400 \
    --python docs/tools/render_sidebar.py -- OUT_FOLDER [--face FACE.obj --model MODEL.hyojo]
(with BLENDER_USER_CONFIG set to a folder whose preferences hide the splash screen)
"""
import argparse
import math
import os
import sys
import traceback

import bpy
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "addon"))
ARGS = argparse.ArgumentParser()
ARGS.add_argument("out")
ARGS.add_argument("--face")
ARGS.add_argument("--model")
ARGS = ARGS.parse_args(sys.argv[sys.argv.index("--") + 1:])
LANGUAGE_PANELS = ("HYOJO_PT_animate", "HYOJO_PT_render")
FACE_PANELS = ("HYOJO_PT_model", "HYOJO_PT_expressions")
ALL_PANELS = ("HYOJO_PT_database", "HYOJO_PT_model", "HYOJO_PT_landmarks", "HYOJO_PT_expressions",
              "HYOJO_PT_animate", "HYOJO_PT_render")


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    return window, area


def move_panels(shown):
    """3.x cannot switch sidebar tabs from a script: the panels come to the open tab (Item) instead,
    above its own, the others closed."""
    for name in ALL_PANELS:
        cls = getattr(bpy.types, name)
        bpy.utils.unregister_class(cls)
        cls.bl_category = "Item"
        cls.bl_order = -1   # before Item's Transform panel
        if name not in shown:
            cls.bl_options = {"DEFAULT_CLOSED"}
        bpy.utils.register_class(cls)


def pack_face():
    from hyojo.blender import mesh_arrays
    from hyojo.core.face_pack import load_face_pack
    pack = load_face_pack()
    offsets, indices = pack.skin_faces()
    return mesh_arrays.new_mesh("face", pack.vertices[:pack.skin_vertex_count], offsets, indices)


def setup():
    import hyojo
    hyojo.register()
    if ARGS.face:
        from hyojo import api
        from hyojo.blender import mesh_arrays
        from hyojo.core.meshio import read_mesh
        mesh = read_mesh(ARGS.face)
        data = mesh_arrays.new_mesh("face", mesh.vertices, mesh.face_offsets, mesh.face_indices, mesh.colors)
    else:
        data = pack_face()
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    obj = bpy.data.objects.new("face", data)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    window, area = view3d()
    area.spaces[0].show_region_ui = True
    if ARGS.face:
        obj.rotation_euler = (math.pi / 2, 0.0, 0.0)  # the database is Y-up, Blender Z-up
        obj.scale = (0.01, 0.01, 0.01)                # and in cm: a head of 25 cm, not 25 m
        bpy.ops.hyojo.load_model(filepath=os.path.abspath(ARGS.model))
        api.add_expression_shape_keys(obj, api.load_model(ARGS.model))
        obj.hyojo.strength_smile_open = 1.0
        obj.data.shape_keys.key_blocks["smile_open"].value = 1.0
        scene = bpy.context.scene
        api.setup_render(scene, obj, engine="EEVEE", resolution=(900, 1000))
        space = area.spaces[0]
        space.shading.type = "MATERIAL"
        space.overlay.show_overlays = False
        space.region_3d.view_perspective = "CAMERA"
        space.region_3d.view_camera_zoom = 8
        scene.camera.data.passepartout_alpha = 1.0   # the frame as it renders, nothing outside it
        move_panels(FACE_PANELS)
    else:
        move_panels(LANGUAGE_PANELS)


def set_language(language):
    prefs = bpy.context.preferences.view
    prefs.language = language
    prefs.use_translate_interface = True


def shoot(language):
    window, area = view3d()
    path = os.path.join(ARGS.out, "full_%s.png" % language)
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot_area(filepath=path)
    ui = next(r for r in area.regions if r.type == "UI")
    print("sidebar width", ui.width, "px, area", area.width, "x", area.height)
    if ARGS.face:
        os.replace(path, os.path.join(ARGS.out, "addon_sidebar.png"))
        return
    image = bpy.data.images.load(path)
    w, h = image.size
    pixels = np.array(image.pixels[:], np.float32).reshape(h, w, 4)
    x0 = ui.x - area.x
    crop = pixels[:, x0:x0 + ui.width]
    out = bpy.data.images.new("sidebar", crop.shape[1], crop.shape[0], alpha=True)
    out.pixels.foreach_set(crop.ravel())
    out.filepath_raw = os.path.join(ARGS.out, "sidebar_%s.png" % language)
    out.file_format = "PNG"
    out.save()


def steps():
    """Each language is set one tick before its picture, so the sidebar has redrawn in it."""
    try:
        action, language = STATE.pop(0)
        (set_language if action == "set" else shoot)(language)
        if STATE:
            return 3.0 if ARGS.face else 1.0   # the viewport's EEVEE needs a few redraws to settle
    except Exception:  # noqa: BLE001
        traceback.print_exc()
    bpy.ops.wm.quit_blender()
    return None


STATE = ([("set", "en_US"), ("set", "en_US"), ("shoot", "en_US")] if ARGS.face else
         [("set", "en_US"), ("shoot", "en_US"), ("set", "ja_JP"), ("shoot", "ja_JP")])
try:
    setup()
except Exception:  # noqa: BLE001
    traceback.print_exc()
    bpy.ops.wm.quit_blender()
bpy.app.timers.register(steps, first_interval=2.0)
