"""Blender UI: one package per sidebar section, each with property_group.py, ops.py, panel.py."""
