"""Blend-relative paths ('//face.hyojo') to absolute ones, and kept working when the .blend moves:
a relative path with no saved .blend has no folder (it would land in Blender's working folder),
and after Save As elsewhere it is rebased onto the file it pointed at."""
import os


def bpy_path(path):
    import bpy
    return bpy.path.abspath(path) if path.startswith("//") else path


def absolute_path(path):
    """The absolute path `path` names, or None when it is relative and the .blend is not saved
    (then it names no place the artist chose)."""
    import bpy
    if not path:
        return None
    if path.startswith("//"):
        return os.path.normpath(bpy.path.abspath(path)) if bpy.data.filepath else None
    return os.path.abspath(path) if os.path.isabs(path) else None


def rebased(path, remembered, prefer_remembered):
    """A '//' path made relative to the .blend's folder again so that it names `remembered` (the
    absolute file it named when it was set), when that file exists and the path no longer names
    it: after Save As (prefer_remembered), or on opening a .blend whose relative file is missing."""
    import bpy
    if not (path.startswith("//") and remembered and bpy.data.filepath and os.path.exists(remembered)):
        return path
    current = absolute_path(path)
    if current == os.path.normpath(remembered) or (not prefer_remembered and os.path.exists(current)):
        return path
    return bpy.path.relpath(remembered)
