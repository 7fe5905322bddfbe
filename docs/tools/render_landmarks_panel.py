"""Screenshots the Landmarks panel for docs/images/landmarks_panel.png: a face of the pack, turned
Z-up and moved, with Auto Place's landmarks, the sidebar at Blender's default width.

    blender -b --factory-startup --python-expr "import bpy; bpy.ops.wm.save_as_mainfile(filepath='/tmp/empty.blend')"
    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup /tmp/empty.blend \
        --python docs/tools/render_landmarks_panel.py
(opening a .blend keeps the splash screen away); then the sidebar is cropped to
docs/images/landmarks_panel.png with the region's place written beside the screenshot.
"""
import json
import os
import sys

import bpy
import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "addon"))
OUT = os.path.join(REPO, "docs", "images", "landmarks_panel_full.png")


def scene():
    import hyojo
    from hyojo import api
    from hyojo.blender import mesh_arrays
    from hyojo.core.face_pack import load_face_pack
    hyojo.register()
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    pack = load_face_pack()
    skin = pack.vertices[:pack.skin_vertex_count] * 0.01   # metres
    z_up = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])   # y up -> z up, the face towards -Y
    data = mesh_arrays.new_mesh("character", skin @ z_up.T + [0.3, 0.0, 1.6], *pack.skin_faces())
    obj = bpy.data.objects.new("character", data)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    api.auto_place_landmarks(obj, bpy.context.scene)


def shoot():
    area = next(a for a in bpy.context.screen.areas if a.type == "VIEW_3D")
    space = area.spaces.active
    space.show_region_ui = True
    window_region = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(area=area, region=window_region):
        bpy.ops.view3d.view_axis(type="FRONT")
        bpy.ops.view3d.view_selected()
    # Blender 3.4 cannot switch the sidebar's tab from Python: the Landmarks panel is shown in the
    # first tab (Item) instead, at the same width.
    from hyojo.editor.landmarks.panel import HYOJO_PT_landmarks
    bpy.utils.unregister_class(HYOJO_PT_landmarks)
    bpy.utils.register_class(type("HYOJO_PT_landmarks_shot", (HYOJO_PT_landmarks,),
                                  {"bl_category": "Item", "bl_idname": "HYOJO_PT_landmarks_shot"}))
    def later():
        try:
            region_ui = next(r for r in area.regions if r.type == "UI")
            bpy.ops.screen.screenshot(filepath=OUT)
            with open(OUT + ".json", "w") as f:
                json.dump({"x": region_ui.x, "y": region_ui.y, "width": region_ui.width, "height": region_ui.height,
                           "window_height": bpy.context.window.height}, f)
        finally:
            bpy.ops.wm.quit_blender()
    bpy.app.timers.register(later, first_interval=3.0)


scene()
bpy.app.timers.register(lambda: (shoot(), None)[1], first_interval=1.0)
