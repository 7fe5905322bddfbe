"""A keyed face leaves Blender as glTF (GLB): its expression keys as morph targets under the names
of the preset they were made with, its speech as morph-weight animation."""
from ..blender.paths import bpy_path
from ..core.atomic import replacing
from ..core.errors import HyojoError


def export_gltf(scene, obj, path, frame_range=None, progress=None):
    """Writes obj to the .glb `path` with Blender's glTF exporter; `frame_range` (first, last)
    defaults to obj's speech, else the scene's range; `progress(fraction, text)` hears about it.
    Returns dict(path, targets, frames)."""
    from ..blender import gltf_export, shape_keys, speech_keys
    if obj is None or obj.type != "MESH" or not shape_keys.hyojo_key_names(obj):
        raise HyojoError("%s has no Hyojo expression keys; select the face and use Generate Expression Keys first"
                         % (obj.name if obj is not None else "Nothing selected"))
    out = bpy_path(path)
    if not out.lower().endswith(".glb"):
        raise HyojoError("%s: the glTF export writes binary glTF; name it .glb" % path)
    first, last = frame_range or speech_keys.utterance_range(obj.data.shape_keys) or (scene.frame_start,
                                                                                        scene.frame_end)
    with replacing(out) as tmp:
        targets = gltf_export.export_glb(scene, obj, tmp, int(first), int(last), progress)
    return {"path": out, "targets": targets, "frames": [int(first), int(last)]}
