"""Scene settings of the Animate section (stored in the .blend)."""
import bpy

from ...core.speech.timing import MORAE_PER_SECOND_DEFAULT
from ...core.speech.voice import DEFAULT_PITCH, DEFAULT_RATE, RATE_RANGE


class HyojoSpeechSettings(bpy.types.PropertyGroup):
    # The voice: none (timing from the rate), espeak-ng, a VOICEVOX query or .lab file with its WAV,
    # or the artist's own recording; or a whole script.
    source: bpy.props.EnumProperty(name="Voice", default="TEXT", description="What the face says and what times it",
                                   items=[
        ("TEXT", "None", "Type the words; timing from the speaking rate, no sound"),
        ("ESPEAK", "espeak-ng", "Type the words; espeak-ng says them (a robotic offline voice): "
                                "its WAV becomes a sound strip and the keys follow it"),
        ("VOICEVOX", "VOICEVOX JSON", "Timing from a VOICEVOX audio_query JSON"),
        ("LAB", ".lab", "Timing from a .lab phoneme label file"),
        ("RECORDING", "Recording", "Your recording of the text: each mora is found in the WAV and keyed there"),
        ("SCRIPT", "Script", "A whole clip from a script (.txt, one utterance per line) or subtitles (.srt)")])
    voice_rate: bpy.props.IntProperty(name="Voice Rate", default=DEFAULT_RATE, min=RATE_RANGE[0], max=RATE_RANGE[1],
                                      description="espeak-ng's speed in words a minute")
    voice_pitch: bpy.props.IntProperty(name="Voice Pitch", default=DEFAULT_PITCH, min=0, max=100,
                                       description="espeak-ng's pitch")
    text: bpy.props.StringProperty(name="Text", default="だいがく", description="Kana, romaji or kanji")
    rate: bpy.props.FloatProperty(name="Rate", default=MORAE_PER_SECOND_DEFAULT, min=1.0, max=20.0,
                                  description="Morae per second (everyday Japanese about 8, careful speech 5-6)")
    easing_a: bpy.props.FloatProperty(name="Ease In/Out", default=10.0, min=0.01, max=60.0,
                                      description="How slowly each mouth shape starts and settles: higher holds "
                                                  "each shape longer and moves faster between them (10 is natural)")
    smile: bpy.props.FloatProperty(name="Smile", default=0.0, min=0.0, max=1.0,
                                   description="Closed smile layered over the speech")
    start: bpy.props.EnumProperty(name="Start", default="AFTER_LAST", items=[
        ("AFTER_LAST", "After the Last", "Start half a second after the face's last Hyojo utterance "
                                         "(at Start Frame when it has none)"),
        ("FRAME", "At Frame", "Start at Start Frame; an utterance already there is replaced")],
        description="Where the next utterance starts")
    start_frame: bpy.props.IntProperty(name="Start Frame", default=1,
                                       description="The frame the utterance starts on (with At Frame, or when the "
                                                   "face has no utterance yet)")
    blinks: bpy.props.BoolProperty(name="Blinks", default=True,
                                   description="Blink while speaking, about 26 times a minute as people do in "
                                               "conversation (needs the blink key, made with the expression keys)")
    markers: bpy.props.BoolProperty(name="Mora Markers", default=False,
                                    description="A timeline marker at each mora, named by its kana; animating "
                                                "again or Remove Hyojo Keys removes them, your own markers stay")
    baked: bpy.props.BoolProperty(name="Baked", default=False,
                                  description="A key on every frame instead of a few editable Bezier keys per mouth "
                                              "shape: follows the easing exactly, not meant for editing by hand")
    timing_file: bpy.props.StringProperty(name="File", subtype="FILE_PATH",
                                          description="VOICEVOX query JSON, .lab file, or script")
    audio_file: bpy.props.StringProperty(name="Audio", subtype="FILE_PATH",
                                         description="WAV to add as a sound strip at the start frame (Recording: "
                                                     "the recording; espeak-ng: where its WAV is written)")
    spelling: bpy.props.BoolProperty(name="As Spelled", default=False,
                                     description="Read kanji as their kana are written (映像 e i o u, as the paper "
                                                 "spells its words) instead of as said (e e o o)")
    # The last Animate's reading warnings, one per line, shown in the panel until the next run.
    reading_warnings: bpy.props.StringProperty(name="Reading Warnings", default="",
                                               description="Words the last Animate read by a fallback (shown "
                                                           "until the next run)")
