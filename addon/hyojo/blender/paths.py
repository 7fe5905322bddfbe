"""Blend-relative paths ('//face.hyojo') to absolute ones; other paths pass through unchanged."""


def bpy_path(path):
    import bpy
    return bpy.path.abspath(path) if path.startswith("//") else path
