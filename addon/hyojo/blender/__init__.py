"""The Blender layer: converts between Blender data and the bpy-free core. Nothing here decides."""
