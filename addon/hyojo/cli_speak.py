"""bin/hyojo speak: Japanese text said by espeak-ng's voice, as a WAV and (optionally) its mora timing."""
import json
import sys

from .cli_types import number

HELP = "say Japanese text with espeak-ng's voice: a WAV, and each mora's time as JSON"


def add_parser(subparsers):
    """Add the ``speak`` subcommand to an argparse subparsers object; returns its parser."""
    from .core.speech import voice
    p = subparsers.add_parser("speak", help=HELP, description=HELP + ". espeak-ng is a formant synthesiser "
                              "(robotic, offline); use VOICEVOX for a natural voice.")
    p.add_argument("text", metavar="TEXT", help="kana, romaji or kanji (kanji need MeCab)")
    p.add_argument("--out", required=True, metavar="LINE.wav", help="the WAV to write (16-bit mono)")
    p.add_argument("--timing", metavar="LINE.json", help="also write the mora timing, as `hyojo morae` prints it")
    add_voice_arguments(p, "--rate")
    p.add_argument("--fps", type=number(above=0, maximum=240), default=24.0, help="frames per second of the timing's frames (default 24)")
    p.add_argument("--spelling", action="store_true", help="read kanji as their kana are written")
    p.set_defaults(run=run)
    return p


def add_voice_arguments(p, rate_flag):
    """espeak-ng's rate (named `rate_flag`), --pitch and --espeak-voice, shared with `animate --voice espeak`."""
    from .core.speech import voice
    p.add_argument(rate_flag, dest="voice_rate", type=number(), default=None, metavar="WPM",
                   help="espeak-ng's speed in words a minute, %d-%d (default %d)"
                        % (voice.RATE_RANGE + (voice.DEFAULT_RATE,)))
    p.add_argument("--pitch", type=number(), default=None, help="espeak-ng's pitch 0-100 (default %d)" % voice.DEFAULT_PITCH)
    p.add_argument("--espeak-voice", default=None, metavar="NAME",
                   help="espeak-ng voice, e.g. ja+f2, ja+m3 (default %s)" % voice.DEFAULT_VOICE)


def voice_settings(args):
    """The espeak-ng options of parsed arguments, as a dict (defaults filled in)."""
    from .core.speech import voice
    return {"rate": voice.DEFAULT_RATE if args.voice_rate is None else args.voice_rate,
            "pitch": voice.DEFAULT_PITCH if args.pitch is None else args.pitch,
            "voice": args.espeak_voice or voice.DEFAULT_VOICE}


def run(args):
    from .core.atomic import write_text_atomically
    from .core.speech import voice
    warnings = []
    settings = voice_settings(args)
    speech = voice.speak_text(args.text, settings["rate"], settings["pitch"], settings["voice"], args.fps,
                              spelling=args.spelling, warnings=warnings)
    for w in warnings:
        sys.stderr.write("speak: %s\n" % w)
    voice.write_wav(args.out, speech.samples, speech.sample_rate)
    if args.timing:
        result = {"text": args.text, "wav": args.out, "sample_rate": speech.sample_rate}
        result.update(settings)
        result.update(speech.timeline.to_dict())
        write_text_atomically(args.timing, json.dumps(result, indent=1, ensure_ascii=False) + "\n")
    spoken = sum(not t.mora.is_pause for t in speech.timeline.morae)
    sys.stderr.write("speak: wrote %s (%.2f s, %d morae)%s\n"
                     % (args.out, speech.duration, spoken, " and " + args.timing if args.timing else ""))
