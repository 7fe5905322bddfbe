"""Registers the add-on's classes in one ordered list (unregistered in reverse), its scene and
object settings, the load handler and the translations. Without a usable native module only the
error panel is registered, so the add-on still enables and says what is wrong."""
import bpy

from . import native

_registered = []
_handlers = []


def _classes():
    """Every class in registration order: property groups before what points at them, and panels in
    the order the sidebar shows them (Database, Model, Landmarks, Expressions, Animate, Render)."""
    from .editor.common import HYOJO_OT_dismiss_error, HYOJO_OT_show_error_details
    from .editor.preferences import HYOJO_AP_preferences
    from .editor.database.ops import HYOJO_OT_import_database, HYOJO_OT_scan_database
    from .editor.database.panel import HYOJO_PT_database
    from .editor.database.property_group import HyojoDatabaseRow
    from .editor.expressions.ops import HYOJO_OT_add_expression_keys, HYOJO_OT_remove_expression_keys
    from .editor.expressions.panel import HYOJO_PT_expressions
    from .editor.landmarks.ops import (HYOJO_OT_add_landmarks, HYOJO_OT_auto_landmarks, HYOJO_OT_save_landmarks,
                                       HYOJO_OT_snap_landmark, HYOJO_OT_snap_landmarks)
    from .editor.landmarks.panel import HYOJO_OT_select_landmark, HYOJO_OT_snap_landmark_menu, HYOJO_PT_landmarks
    from .editor.landmarks.property_group import HyojoLandmarkSettings
    from .editor.expressions.property_group import HyojoObjectSettings
    from .editor.model.ops import HYOJO_OT_build_model, HYOJO_OT_load_model, HYOJO_OT_save_model_as
    from .editor.model.panel import HYOJO_PT_model
    from .editor.model.property_group import HyojoSceneSettings
    from .editor.render.ops import (HYOJO_OT_export_gltf, HYOJO_OT_render_clip, HYOJO_OT_render_contact_sheet,
                                    HYOJO_OT_setup_render)
    from .editor.render.ops import HYOJO_OT_cancel_render
    from .editor.render.property_group import HyojoRenderJob
    from .editor.render.panel import HYOJO_PT_render
    from .editor.render.property_group import HyojoRenderSettings
    from .editor.speech.ops import HYOJO_OT_animate_speech
    from .editor.speech.panel import HYOJO_PT_animate
    from .editor.speech.property_group import HyojoSpeechSettings
    return [HYOJO_AP_preferences, HyojoDatabaseRow, HyojoSceneSettings, HyojoObjectSettings,
            HYOJO_OT_show_error_details, HYOJO_OT_dismiss_error, HYOJO_OT_scan_database, HYOJO_OT_build_model, HYOJO_OT_load_model,
            HYOJO_OT_save_model_as, HYOJO_OT_import_database, HYOJO_OT_save_landmarks,
            HYOJO_OT_add_expression_keys, HYOJO_OT_remove_expression_keys,
            HyojoLandmarkSettings, HYOJO_OT_auto_landmarks, HYOJO_OT_add_landmarks, HYOJO_OT_snap_landmarks,
            HYOJO_OT_snap_landmark, HYOJO_OT_snap_landmark_menu, HYOJO_OT_select_landmark,
            HYOJO_PT_database, HYOJO_PT_model, HYOJO_PT_landmarks, HYOJO_PT_expressions,
            HyojoSpeechSettings, HYOJO_OT_animate_speech, HYOJO_PT_animate,
            HyojoRenderSettings, HYOJO_OT_setup_render, HYOJO_OT_render_clip, HYOJO_OT_render_contact_sheet,
            HYOJO_OT_export_gltf, HyojoRenderJob, HYOJO_OT_cancel_render, HYOJO_PT_render]


# (type, attribute) of every setting the add-on adds to Blender's types; _setting_properties()
# gives their properties in this order.
SETTINGS = (("Scene", "hyojo"), ("Object", "hyojo"), ("Scene", "hyojo_speech"), ("Scene", "hyojo_render"),
            ("WindowManager", "hyojo_last_error"), ("WindowManager", "hyojo_render_job"),
            ("Object", "hyojo_landmarks"), ("WindowManager", "hyojo_last_error_section"))


def _setting_properties():
    from .editor.expressions.property_group import HyojoObjectSettings
    from .editor.model.property_group import HyojoSceneSettings
    from .editor.render.property_group import HyojoRenderJob, HyojoRenderSettings
    from .editor.speech.property_group import HyojoSpeechSettings
    from .editor.landmarks.property_group import HyojoLandmarkSettings
    return [bpy.props.PointerProperty(type=HyojoSceneSettings), bpy.props.PointerProperty(type=HyojoObjectSettings),
            bpy.props.PointerProperty(type=HyojoSpeechSettings), bpy.props.PointerProperty(type=HyojoRenderSettings),
            bpy.props.StringProperty(), bpy.props.PointerProperty(type=HyojoRenderJob),
            bpy.props.PointerProperty(type=HyojoLandmarkSettings), bpy.props.StringProperty()]


def register():
    from .locale import translations
    bpy.app.translations.register(__package__, translations())
    from .core.errors import HyojoError
    from .core.face_pack import check_face_pack
    try:
        native.load()
        check_face_pack()
    except (native.NativeModuleError, HyojoError) as error:
        from .editor.native_error import HYOJO_PT_native_error
        if isinstance(error, HyojoError):
            HYOJO_PT_native_error.title = "The face pack cannot be read"
        HYOJO_PT_native_error.message = str(error)
        bpy.utils.register_class(HYOJO_PT_native_error)
        _registered.append(HYOJO_PT_native_error)
        return
    for cls in _classes():
        bpy.utils.register_class(cls)
        _registered.append(cls)
    for (owner, name), prop in zip(SETTINGS, _setting_properties()):
        setattr(getattr(bpy.types, owner), name, prop)
    from .editor.model.ops import rebase_model_paths, reload_model_on_open
    bpy.app.handlers.load_post.append(reload_model_on_open)
    _handlers.append((bpy.app.handlers.load_post, reload_model_on_open))
    bpy.app.handlers.save_post.append(rebase_model_paths)
    _handlers.append((bpy.app.handlers.save_post, rebase_model_paths))
    from .editor.landmarks.ops import mirror_moved_landmarks
    bpy.app.handlers.depsgraph_update_post.append(mirror_moved_landmarks)
    _handlers.append((bpy.app.handlers.depsgraph_update_post, mirror_moved_landmarks))


def unregister():
    for handlers, handler in _handlers:
        if handler in handlers:
            handlers.remove(handler)
    _handlers.clear()
    from .editor.landmarks.panel import release_previews
    release_previews()
    for owner, name in SETTINGS:
        if hasattr(getattr(bpy.types, owner), name):
            delattr(getattr(bpy.types, owner), name)
    for cls in reversed(_registered):
        bpy.utils.unregister_class(cls)
    _registered.clear()
    bpy.app.translations.unregister(__package__)
