"""Scene settings of the Render section (stored in the .blend)."""
import bpy


class HyojoRenderSettings(bpy.types.PropertyGroup):
    engine: bpy.props.EnumProperty(name="Engine", default="EEVEE", description="The render engine Set Up chooses",
                                   items=[
        ("EEVEE", "EEVEE", "Fast, renders headless"), ("CYCLES", "Cycles", "Path traced (denoiser off)"),
        ("WORKBENCH", "Workbench", "Solid shading, quickest")])
    view: bpy.props.EnumProperty(name="View", default="front", description="Where Set Up puts the camera", items=[
        ("front", "Front", "Camera straight in front of the face"),
        ("three_quarter", "Three-quarter", "Camera 35 degrees to the side")])
    resolution_x: bpy.props.IntProperty(name="Width", default=960, min=64, max=8192,
                                        description="Picture width in pixels that Set Up gives the scene")
    resolution_y: bpy.props.IntProperty(name="Height", default=720, min=64, max=8192,
                                        description="Picture height in pixels that Set Up gives the scene")
    samples: bpy.props.IntProperty(name="Samples", default=16, min=1, max=4096,
                                   description="Render samples a frame (EEVEE, Cycles): more is smoother and slower")
    captions: bpy.props.BoolProperty(name="Captions", default=False,
                                     description="Show the current word and mora at the bottom of the frame")
    movie_path: bpy.props.StringProperty(name="Movie", subtype="FILE_PATH", default="//hyojo_clip.mp4",
                                         description="Where Render Clip writes the MP4 (// is the .blend's folder)")
    clip_range: bpy.props.EnumProperty(name="Frames", default="SCENE", items=[
        ("SCENE", "Scene Range", "The scene's frame range (Output Properties)"),
        ("SPEECH", "Speech", "From the face's first Hyojo utterance to the end of its last"),
        ("CHOSEN", "Chosen", "The frames set here")], description="Which frames Render Clip renders")
    clip_first: bpy.props.IntProperty(name="First", default=1, min=0, description="The clip's first frame")
    clip_last: bpy.props.IntProperty(name="Last", default=250, min=0, description="The clip's last frame")
    sheet_path: bpy.props.StringProperty(name="Contact Sheet", subtype="FILE_PATH", default="//hyojo_sheet.png",
                                         description="Where Render Contact Sheet writes its PNG (one tile per mouth "
                                                     "shape)")
    gltf_path: bpy.props.StringProperty(name="glTF", subtype="FILE_PATH", default="//hyojo_face.glb",
                                        description="Where Export glTF writes the face and its speech (.glb)")


class HyojoRenderJob(bpy.types.PropertyGroup):
    """The clip rendering in the background now (on the window manager: not saved in the .blend)."""
    running: bpy.props.BoolProperty(name="Running", default=False, description="A clip is rendering")
    progress: bpy.props.FloatProperty(name="Progress", default=0.0, min=0.0, max=1.0, subtype="FACTOR",
                                      description="Share of the clip's frames rendered")
    status: bpy.props.StringProperty(name="Status", default="", description="Frames done, time a frame, time left")
    cancel: bpy.props.BoolProperty(name="Cancel", default=False, description="Set to stop the render")
