"""Scene settings of the Render section (stored in the .blend)."""
import bpy


class HyojoRenderSettings(bpy.types.PropertyGroup):
    engine: bpy.props.EnumProperty(name="Engine", default="EEVEE", items=[
        ("EEVEE", "EEVEE", "Fast, renders headless"), ("CYCLES", "Cycles", "Path traced (denoiser off)"),
        ("WORKBENCH", "Workbench", "Solid shading, quickest")])
    view: bpy.props.EnumProperty(name="View", default="front", items=[
        ("front", "Front", "Camera straight in front of the face"),
        ("three_quarter", "Three-quarter", "Camera 35 degrees to the side")])
    resolution_x: bpy.props.IntProperty(name="Width", default=960, min=64, max=8192)
    resolution_y: bpy.props.IntProperty(name="Height", default=720, min=64, max=8192)
    samples: bpy.props.IntProperty(name="Samples", default=16, min=1, max=4096)
    captions: bpy.props.BoolProperty(name="Captions", default=False,
                                     description="Show the current word and mora at the bottom of the frame")
    movie_path: bpy.props.StringProperty(name="Movie", subtype="FILE_PATH", default="//hyojo_clip.mp4")
    sheet_path: bpy.props.StringProperty(name="Contact Sheet", subtype="FILE_PATH", default="//hyojo_sheet.png")
    gltf_path: bpy.props.StringProperty(name="glTF", subtype="FILE_PATH", default="//hyojo_face.glb")
