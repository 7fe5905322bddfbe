"""bin/hyojo export, inside headless Blender: a .blend with a Hyojo face -> .glb (glTF morph targets
and their speech animation), through Blender's own glTF exporter.

blender -b --factory-startup CLIP.blend --python export_job.py -- OUT.glb [OBJECT]
Exit codes: 0 done, 2 an error (one line on stderr). Prints the summary as JSON on stdout.
"""
import json
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import bpy  # noqa: E402

from hyojo import api  # noqa: E402
from hyojo.blender.shape_keys import hyojo_key_names  # noqa: E402
from hyojo.core.errors import HyojoError  # noqa: E402


def face_object(name):
    """The object named `name`, else the one object with Hyojo's expression keys."""
    if name:
        if name not in bpy.data.objects:
            raise HyojoError("%s: no object named %s" % (bpy.data.filepath, name))
        return bpy.data.objects[name]
    faces = [o for o in bpy.context.scene.objects if o.type == "MESH" and hyojo_key_names(o)]
    if len(faces) != 1:
        raise HyojoError("%s: %s; name the face with --object" % (
            bpy.data.filepath, "no object has Hyojo keys" if not faces else
            "%d objects have Hyojo keys (%s)" % (len(faces), ", ".join(o.name for o in faces))))
    return faces[0]


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    try:
        out = os.path.abspath(args[0])
        summary = api.export_gltf(bpy.context.scene, face_object(args[1] if len(args) > 1 else None), out)
        sys.stderr.write("export: wrote %s (%d morph targets, frames %d-%d)\n"
                         % (out, len(summary["targets"]), *summary["frames"]))
        sys.stdout.write("HYOJO_SUMMARY " + json.dumps(summary, ensure_ascii=False) + "\n")
        code = 0
    except HyojoError as error:
        sys.stderr.write("export: error: %s\n" % error)
        code = 2
    except Exception:  # noqa: BLE001
        sys.stderr.write(traceback.format_exc())
        code = 2
    sys.stdout.flush()
    os._exit(code)


if __name__ == "__main__":  # Blender runs it with --python; importing it (the import test) runs nothing
    main()
