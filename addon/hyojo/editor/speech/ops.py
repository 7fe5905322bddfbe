"""The Animate operator: text (silent or said by espeak-ng), a recording, VOICEVOX, label or script
timing onto the active face's keys."""
import os

import bpy

from ... import api
from ...core.errors import HyojoError
from ..common import FaceOperator, report_failure


class HYOJO_OT_animate_speech(FaceOperator):
    """Key the active face's expression keys to say the text (or follow the timing file)"""
    bl_idname = "hyojo.animate_speech"
    bl_label = "Animate"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        s = context.scene.hyojo_speech
        obj = context.active_object
        options = dict(easing="sigmoid", a=s.easing_a, naming=obj.hyojo.naming, per_frame=s.baked, blinks=s.blinks)
        sound = s.audio_file or None
        start = s.start_frame if s.start == "FRAME" else (api.next_start_frame(obj) or s.start_frame)
        try:
            s.reading_warnings = ""
            if s.source == "SCRIPT":
                results = api.animate_script(obj, s.timing_file, start, spelling=s.spelling, **options)
                self._add_markers(context, s, [r for r in results if "error" not in r])
                return self._report_script(s, results)
            if s.source == "TEXT":
                result = api.animate_text(obj, s.text, start, rate=s.rate, smile=s.smile, sound=sound,
                                          spelling=s.spelling, **options)
                self._report_warnings(s, result["warnings"])
            elif s.source == "ESPEAK":
                result = api.animate_espeak(obj, s.text, s.audio_file or _default_voice_path(start),
                                            start, rate=s.voice_rate, pitch=s.voice_pitch, smile=s.smile,
                                            spelling=s.spelling, **options)
                self._report_warnings(s, result["warnings"])
            elif s.source == "RECORDING":
                if not s.audio_file:
                    raise HyojoError("choose the recording (a WAV of the text) under Audio")
                result = api.animate_recording(obj, s.audio_file, s.text, start, smile=s.smile,
                                               spelling=s.spelling, **options)
                self._report_warnings(s, result["warnings"])
            elif s.source == "VOICEVOX":
                result = api.animate_voicevox(obj, api.bpy_path(s.timing_file), sound, start, smile=s.smile,
                                              **options)
            else:
                result = api.animate_lab(obj, api.bpy_path(s.timing_file), sound, start, smile=s.smile,
                                         **options)
            self._add_markers(context, s, [result])
        except Exception as error:  # noqa: BLE001
            return report_failure(self, error)
        self.report({"INFO"}, "Keyed %d morae, frames %d-%d" % (result["morae"], result["start_frame"],
                                                                 result["end_frame"]))
        return {"FINISHED"}

    @staticmethod
    def _add_markers(context, s, results):
        if s.markers:
            for result in results:
                api.add_mora_markers(context.scene, result)

    def _report_warnings(self, s, warnings):
        """Words read by a fallback: reported, and kept for the panel to show."""
        for w in warnings:
            self.report({"WARNING"}, w)
        s.reading_warnings = "\n".join(warnings)

    def _report_script(self, s, results):
        self._report_warnings(s, ["line %d: %s" % (r["line"], w) for r in results for w in r.get("warnings", [])])
        failed = [r for r in results if "error" in r]
        for r in failed:
            self.report({"WARNING"}, "line %d: %s" % (r["line"], r["error"]))
        self.report({"INFO"}, "%d utterances keyed, %d failed" % (len(results) - len(failed), len(failed)))
        return {"FINISHED"}


def _default_voice_path(start_frame):
    """espeak-ng's WAV beside the saved .blend (//hyojo_voice_F.wav), or in Blender's temporary folder."""
    name = "hyojo_voice_%d.wav" % start_frame
    return "//" + name if bpy.data.filepath else os.path.join(bpy.app.tempdir or "/tmp", name)
