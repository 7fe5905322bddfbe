"""The Blender-layer fixtures (blender_tests/blender_scene.py) for the tests in this folder."""
from blender_scene import addon, keyed_face, model_path, scene  # noqa: F401
