"""A face and its speech to glTF through Blender's own exporter (io_scene_gltf2): every shape key a
morph target (names in the mesh's extras.targetNames), the speech one morph-weight animation on the
scene's timeline. The exporter writes each NLA strip as its own animation at the strip's local
time, so the weights Blender evaluates are baked into one active Action for the export, and the
scene is put back as it was afterwards."""
import addon_utils
import bpy
import numpy as np

from ..core.errors import HyojoError
from .compat import operator_options
from .speech_keys import weights_action

BAKED_ACTION = "Hyojo glTF bake"
EXPORTER = "io_scene_gltf2"


def sampled_weights(scene, obj, names, first, last, progress=None):
    """(frames, weights (n, len(names))) of obj's shape keys as Blender evaluates them (NLA strips,
    drivers, the artist's own keys) on frames first..last: one evaluation per frame."""
    key = obj.data.shape_keys
    frames = np.arange(first, last + 1)
    weights = np.empty((len(frames), len(names)), np.float32)
    current = scene.frame_current
    try:
        for i, frame in enumerate(frames):
            scene.frame_set(int(frame))
            weights[i] = [key.key_blocks[n].value for n in names]
            if progress and i % 24 == 0:
                progress(0.8 * i / len(frames), "sampling frame %d" % frame)
    finally:
        scene.frame_set(current)
    return frames, weights


def exporter_options(path):
    """The exporter's settings for a face clip, keeping only those this Blender's exporter has.
    Active actions only: export_nla_strips=False in 3.x's exporter; 4.x's replaced it with
    export_animation_mode, whose ACTIVE_ACTIONS is the same choice, and added
    export_morph_animation (shape-key animation, on)."""
    wanted = dict(filepath=path, export_format="GLB", use_selection=True, export_apply=False,
                  export_morph=True, export_morph_normal=True, export_morph_animation=True,
                  export_animations=True, export_force_sampling=True, export_frame_step=1, export_nla_strips=False,
                  export_animation_mode="ACTIVE_ACTIONS", export_optimize_animation_size=False,
                  export_cameras=False, export_lights=False, export_extras=False)
    return operator_options(bpy.ops.export_scene.gltf, wanted)


def export_glb(scene, obj, path, first, last, progress=None):
    """Writes obj (only) to the GLB `path`: its shape keys as morph targets and their weights on
    frames first..last as one animation (time = frame / fps); `progress(fraction, text)` hears
    about it. Returns the target names."""
    if not addon_utils.check(EXPORTER)[1]:  # bundled with Blender, but an artist may have disabled it
        addon_utils.enable(EXPORTER, default_set=False)
        if not addon_utils.check(EXPORTER)[1]:
            raise HyojoError("Blender's glTF exporter (%s) cannot be enabled; enable it in Preferences > Add-ons"
                             % EXPORTER)
    key = obj.data.shape_keys
    names = [block.name for block in key.key_blocks[1:]]
    frames, weights = sampled_weights(scene, obj, names, first, last, progress)
    baked = weights_action(BAKED_ACTION, frames, weights, names)
    ad = key.animation_data or key.animation_data_create()
    kept = dict(action=ad.action, use_nla=ad.use_nla, active=bpy.context.view_layer.objects.active,
                selected=[o for o in bpy.context.view_layer.objects if o.select_get()])
    try:
        ad.action, ad.use_nla = baked, False
        for other in kept["selected"]:
            other.select_set(False)
        obj.select_set(True)
        bpy.context.view_layer.objects.active = obj
        if progress:
            progress(0.8, "writing %d morph targets" % len(names))
        bpy.ops.export_scene.gltf(**exporter_options(path))
    finally:
        ad.action, ad.use_nla = kept["action"], kept["use_nla"]
        bpy.data.actions.remove(baked)
        obj.select_set(False)
        for other in kept["selected"]:
            other.select_set(True)
        bpy.context.view_layer.objects.active = kept["active"]
        scene.frame_set(scene.frame_current)
    return names
