"""Scene settings of the Animate section (stored in the .blend)."""
import bpy

from ...core.speech.timing import MORAE_PER_SECOND_DEFAULT


class HyojoSpeechSettings(bpy.types.PropertyGroup):
    source: bpy.props.EnumProperty(name="Source", default="TEXT", items=[
        ("TEXT", "Text", "Type the words; timing from the speaking rate"),
        ("VOICEVOX", "VOICEVOX", "Timing from a VOICEVOX audio_query JSON"),
        ("LAB", "Label", "Timing from a .lab phoneme label file"),
        ("SCRIPT", "Script", "A whole clip from a script (.txt, one utterance per line) or subtitles (.srt)")])
    text: bpy.props.StringProperty(name="Text", default="だいがく", description="Kana, romaji or kanji")
    rate: bpy.props.FloatProperty(name="Rate", default=MORAE_PER_SECOND_DEFAULT, min=1.0, max=20.0,
                                  description="Morae per second (everyday Japanese about 8, careful speech 5-6)")
    easing_a: bpy.props.FloatProperty(name="Easing a", default=10.0, min=0.01, max=60.0,
                                      description="Sigmoid coefficient of the transitions (paper eq. 4)")
    smile: bpy.props.FloatProperty(name="Smile", default=0.0, min=0.0, max=1.0,
                                   description="Closed smile layered over the speech")
    start_frame: bpy.props.IntProperty(name="Start Frame", default=1)
    timing_file: bpy.props.StringProperty(name="File", subtype="FILE_PATH",
                                          description="VOICEVOX query JSON, .lab file, or script")
    audio_file: bpy.props.StringProperty(name="Audio", subtype="FILE_PATH",
                                         description="WAV to add as a sound strip at the start frame")
    spelling: bpy.props.BoolProperty(name="As Spelled", default=False,
                                     description="Read kanji as their kana are written (映像 e i o u, as the paper "
                                                 "spells its words) instead of as said (e e o o)")
    # The last Animate's reading warnings, one per line, shown in the panel until the next run.
    reading_warnings: bpy.props.StringProperty(name="Reading Warnings", default="")
