"""Run by blender_tests/test_blender_classes.py in a real Blender window (under Xvfb): install the
zip, enable it, build a model with the operator, generate keys, undo, take screenshots, disable.
Writes a JSON report to the path after '--'.

blender --factory-startup --python scenario_ui_session.py -- REPORT.json ZIP DB_DIR FACE.obj SHOTS_DIR"""
import json
import sys
import traceback

import bpy

report_path, zip_path, db_dir, face_path, shots = sys.argv[sys.argv.index("--") + 1:]
report = {"steps": []}


def step(name, **values):
    report["steps"].append(name)
    report.update(values)


def view3d_context():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return {"window": window, "screen": window.screen, "area": area, "region": region}


def run():
    bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    bpy.ops.preferences.addon_enable(module="hyojo")
    step("enabled", panels=sorted(c for c in dir(bpy.types) if c.startswith("HYOJO_")))
    import hyojo
    from hyojo.blender import mesh_arrays
    from hyojo.core.meshio import read_mesh
    step("imported", package_file=hyojo.__file__)

    scene = bpy.context.scene
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene.hyojo.database_dir = db_dir
    scene.hyojo.model_path = report_path.replace(".json", ".hyojo")
    bpy.ops.hyojo.scan_database()
    assert bpy.ops.hyojo.build_model() == {"FINISHED"}
    step("built", subjects=scene.hyojo.model_subjects, components=scene.hyojo.model_components,
         accuracy=scene.hyojo.model_accuracy)

    face = read_mesh(face_path)
    obj = bpy.data.objects.new("face", mesh_arrays.new_mesh("face", face.vertices, face.face_offsets,
                                                               face.face_indices))
    scene.collection.objects.link(obj)
    obj.rotation_euler = (1.5708, 0, 0)
    obj.scale = (0.05, 0.05, 0.05)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.ops.ed.undo_push(message="face added")
    with bpy.context.temp_override(**view3d_context()):
        # As from the UI: the operator's own undo step (scripts skip it unless asked).
        assert bpy.ops.hyojo.add_expression_keys("EXEC_DEFAULT", True) == {"FINISHED"}
    keys = [k.name for k in bpy.data.objects["face"].data.shape_keys.key_blocks]
    with bpy.context.temp_override(**view3d_context()):
        bpy.ops.ed.undo()
    after_undo = bpy.data.objects["face"].data.shape_keys
    step("undo", keys=keys, keys_after_undo=None if after_undo is None else [k.name for k in after_undo.key_blocks])

    with bpy.context.temp_override(**view3d_context()):
        bpy.ops.hyojo.add_expression_keys()
    obj = bpy.data.objects["face"]
    obj.data.shape_keys.key_blocks["smile_open"].value = 1.0
    ctx = view3d_context()
    space = ctx["area"].spaces[0]
    space.show_region_ui = True
    for region in ctx["area"].regions:
        if region.type == "UI" and hasattr(region, "active_panel_category"):  # Blender 4.0+
            region.active_panel_category = "Hyojo"
        elif region.type == "UI":
            # 3.x cannot switch sidebar tabs from a script: show the panels in the open tab instead.
            for name in ("HYOJO_PT_database", "HYOJO_PT_model", "HYOJO_PT_expressions"):
                cls = getattr(bpy.types, name)
                bpy.utils.unregister_class(cls)
                cls.bl_category = "Item"
                if name == "HYOJO_PT_database":
                    cls.bl_options = {"DEFAULT_CLOSED"}  # room for the sliders in the picture
                bpy.utils.register_class(cls)
    from mathutils import Quaternion
    space.region_3d.view_rotation = Quaternion((1, 0, 0), 1.5708)  # front view, looking along +y
    space.region_3d.view_perspective = "ORTHO"
    from mathutils import Vector
    space.region_3d.view_location = obj.matrix_world @ Vector(face.vertices.mean(axis=0).tolist())
    space.region_3d.view_distance = 1.6
    space.overlay.show_floor = False
    space.shading.type = "SOLID"
    bpy.app.timers.register(screenshot, first_interval=1.0)


def screenshot():
    try:
        ctx = view3d_context()
        with bpy.context.temp_override(**ctx):
            bpy.ops.screen.screenshot_area(filepath=shots + "/addon_panels.png")
        step("screenshot")
        for name in ("HYOJO_PT_database", "HYOJO_PT_model", "HYOJO_PT_expressions"):
            getattr(bpy.types, name).bl_category = "Hyojo"
        bpy.ops.preferences.addon_disable(module="hyojo")
        left = sorted(c for c in dir(bpy.types) if c.startswith("HYOJO_"))
        handlers = [h.__name__ for h in bpy.app.handlers.load_post if "hyojo" in getattr(h, "__module__", "")]
        step("disabled", classes_left=left, handlers_left=handlers, scene_settings_left=hasattr(bpy.types.Scene, "hyojo"))
    except Exception:  # noqa: BLE001 - the report carries it to the test
        report["error"] = traceback.format_exc()
    finish()
    return None


def finish():
    with open(report_path, "w") as f:
        json.dump(report, f, indent=1)
    bpy.ops.wm.quit_blender()


def start():
    try:
        run()
    except Exception:  # noqa: BLE001
        report["error"] = traceback.format_exc()
        finish()
    return None


bpy.app.timers.register(start, first_interval=0.5)
