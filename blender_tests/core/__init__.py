"""Tests of the bpy-free core, hyojo.core, one folder per stage (a package, so names may repeat across folders)."""
