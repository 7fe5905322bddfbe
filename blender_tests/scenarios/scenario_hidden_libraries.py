"""A fresh Blender that cannot see the system's libsvm, OpenMesh and METIS (test_addon_packages.py
hides them) installs the add-on zip, enables it, builds a model of the sample database, keys a new
face and its speech, and reports what it loaded. Args after --: REPORT.json ZIP WORK_DIR."""
import ctypes
import json
import os
import sys
import traceback

import bpy

report, zip_path, work = sys.argv[sys.argv.index("--") + 1:][:3]
result = {}
try:
    result["system_copies_loadable"] = []
    for name in ("libsvm.so.3", "libOpenMeshCore.so.9.0", "libmetis.so.5"):
        try:
            ctypes.CDLL(name)
            result["system_copies_loadable"].append(name)
        except OSError:
            pass
    bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    bpy.ops.preferences.addon_enable(module="hyojo")
    import hyojo
    from hyojo import api, native
    from hyojo.blender import mesh_arrays
    from hyojo.core.meshio import read_mesh
    from hyojo.core.sample.sample_database import write_sample_database
    result["package_file"] = hyojo.__file__
    result["native_file"] = native.load().__file__
    db = os.path.join(work, "db")
    write_sample_database(db, subjects=4, extra_faces=1)
    model = api.build_model(db)
    mesh = read_mesh(os.path.join(db, "new_faces", "s004.obj"))
    obj = bpy.data.objects.new("face", mesh_arrays.new_mesh("face", mesh.vertices, mesh.face_offsets,
                                                            mesh.face_indices))
    bpy.context.scene.collection.objects.link(obj)
    result["keys"] = api.add_expression_shape_keys(obj, model, naming="vrm")
    spoken = api.animate_text(obj, "あいうえお", start_frame=1)
    result["speech_action"] = spoken["action"]
    # Speech is a few editable keys per mouth target, on the channels that move there.
    result["keyframes"] = sum(len(fc.keyframe_points) for fc in bpy.data.actions[spoken["action"]].fcurves)
    with open("/proc/self/maps") as f:
        result["mapped"] = sorted({line.split()[-1] for line in f if ".so" in line})
except Exception:  # noqa: BLE001
    result["error"] = traceback.format_exc()
with open(report, "w") as f:
    json.dump(result, f)
