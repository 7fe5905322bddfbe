"""Per-object landmark settings (object.hyojo_landmarks)."""
import bpy


class HyojoLandmarkSettings(bpy.types.PropertyGroup):
    mirror: bpy.props.BoolProperty(
        name="Mirror", default=True,
        description="Moving a landmark that has a twin on the other side of the face (pupils, eye and mouth "
                    "corners) moves the twin to the mirrored place; off to move each on its own")
    show_picture: bpy.props.BoolProperty(name="Show Picture", default=True,
                                         description="Show where each landmark goes on a reference face")


def settings(obj):
    return obj.hyojo_landmarks
