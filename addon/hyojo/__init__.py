"""Hyojo: expression and speech animation for any face, from a database of 3D face scans."""

bl_info = {
    "name": "Hyojo",
    "author": "Hyojo developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Hyojo",
    "description": "Expression and speech shape keys from a 3D face-scan database",
    "category": "Animation",
}


def register():
    from . import blender_classes
    blender_classes.register()


def unregister():
    from . import blender_classes
    blender_classes.unregister()
