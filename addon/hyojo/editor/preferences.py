"""The add-on's preferences: where the built-in face pack comes from (its licence asks for credit)."""
import bpy

from ..core.face_pack import DEFAULT_PATH

CREDITS = (
    "Built-in face pack: ICT-FaceKit (github.com/ICT-VGL/ICT-FaceKit)",
    "MIT License, Copyright (c) 2020 USC Institute for Creative Technologies",
    "Li et al., Learning Formation of Physically-Based Face Attributes, CVPR 2020",
)


class HYOJO_AP_preferences(bpy.types.AddonPreferences):
    # The add-on's own module name: "hyojo", or "bl_ext.<repository>.hyojo" as a 4.2+ extension.
    bl_idname = __package__.rpartition(".")[0]

    def draw(self, context):
        col = self.layout.column(align=True)
        col.label(text="Credits", icon="INFO")
        for line in CREDITS:
            col.label(text=line)
        col.label(text="Pack: %s (licence beside it)" % DEFAULT_PATH)
