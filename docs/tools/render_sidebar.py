"""The Animate and Render panels at Blender's default sidebar width, in English and Japanese, for
docs/addon.md (a real window: run under Xvfb).

xvfb-run -a -s "-screen 0 1400x1500x24" blender -p 0 0 1280 1400 \
    --python docs/tools/render_sidebar.py -- OUT_FOLDER
(with BLENDER_USER_CONFIG set to a folder whose preferences hide the splash screen)
"""
import os
import sys
import traceback

import bpy
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "addon"))
OUT = sys.argv[sys.argv.index("--") + 1]
PANELS = ("HYOJO_PT_animate", "HYOJO_PT_render")
HIDDEN = ("HYOJO_PT_database", "HYOJO_PT_model", "HYOJO_PT_expressions")


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    return window, area


def setup():
    import hyojo
    from hyojo.blender import mesh_arrays
    from hyojo.core.face_pack import load_face_pack
    hyojo.register()
    pack = load_face_pack()
    offsets, indices = pack.skin_faces()
    obj = bpy.data.objects.new("face", mesh_arrays.new_mesh("face", pack.vertices[:pack.skin_vertex_count],
                                                            offsets, indices))
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    window, area = view3d()
    area.spaces[0].show_region_ui = True
    # 3.x cannot switch sidebar tabs from a script: the panels come to the open tab instead
    for name in PANELS + HIDDEN:
        cls = getattr(bpy.types, name)
        bpy.utils.unregister_class(cls)
        cls.bl_category = "Item"
        if name in HIDDEN:
            cls.bl_options = {"DEFAULT_CLOSED"}
        bpy.utils.register_class(cls)


def set_language(language):
    prefs = bpy.context.preferences.view
    prefs.language = language
    prefs.use_translate_interface = True


def shoot(language):
    window, area = view3d()
    path = os.path.join(OUT, "full_%s.png" % language)
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screenshot_area(filepath=path)
    ui = next(r for r in area.regions if r.type == "UI")
    image = bpy.data.images.load(path)
    w, h = image.size
    pixels = np.array(image.pixels[:], np.float32).reshape(h, w, 4)
    x0 = ui.x - area.x
    crop = pixels[:, x0:x0 + ui.width]
    out = bpy.data.images.new("sidebar", crop.shape[1], crop.shape[0], alpha=True)
    out.pixels.foreach_set(crop.ravel())
    out.filepath_raw = os.path.join(OUT, "sidebar_%s.png" % language)
    out.file_format = "PNG"
    out.save()
    print("sidebar width", ui.width, "px, area", area.width, "x", area.height)


def steps():
    """Each language is set one tick before its picture, so the sidebar has redrawn in it."""
    try:
        action, language = STATE.pop(0)
        (set_language if action == "set" else shoot)(language)
        if STATE:
            return 1.0
    except Exception:  # noqa: BLE001
        traceback.print_exc()
    bpy.ops.wm.quit_blender()
    return None


STATE = [("set", "en_US"), ("shoot", "en_US"), ("set", "ja_JP"), ("shoot", "ja_JP")]
try:
    setup()
except Exception:  # noqa: BLE001
    traceback.print_exc()
    bpy.ops.wm.quit_blender()
bpy.app.timers.register(steps, first_interval=2.0)
