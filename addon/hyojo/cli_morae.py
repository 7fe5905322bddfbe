"""bin/hyojo morae: text to morae with vowels, lip-closure flags and timing, printed as JSON."""
import json
import sys

from .core.errors import HyojoError

HELP = "read Japanese text into morae with vowels, closure flags and timing (JSON)"


def add_parser(subparsers):
    """Add the ``morae`` subcommand to an argparse subparsers object; returns its parser."""
    from .core.speech.timing import MORAE_PER_SECOND_DEFAULT
    p = subparsers.add_parser("morae", help=HELP, description=HELP + ". Kanji need MeCab (Debian packages "
                              "mecab and mecab-ipadic-utf8); kana and romaji do not.")
    p.add_argument("text", nargs="?", metavar="TEXT",
                   help="kana, romaji (Hepburn or kunrei) or kanji text; optional with --voicevox/--lab, "
                        "where it only supplies source spans")
    p.add_argument("--rate", type=float, default=None,
                   help="morae per second for planned timing (default %g)" % MORAE_PER_SECOND_DEFAULT)
    p.add_argument("--fps", type=float, default=24.0, help="frames per second (default 24)")
    source = p.add_mutually_exclusive_group()
    source.add_argument("--voicevox", metavar="Q.json", help="take timing from a VOICEVOX audio_query JSON file")
    source.add_argument("--lab", metavar="L.lab", help="take timing from a phoneme label file (seconds or 100 ns)")
    p.add_argument("--lab-units", choices=("auto", "seconds", "100ns"), default="auto",
                   help="time units of --lab (default: detect)")
    p.set_defaults(run=run)
    return p


def build(args):
    """The JSON-ready result for parsed arguments (run() prints it)."""
    from .core.speech import timing
    from .core.speech.morae import text_to_morae, vowels
    imported = args.voicevox or args.lab
    if args.text is None and not imported:
        raise HyojoError("give TEXT to read, or --voicevox Q.json / --lab L.lab to import timing")
    if imported and args.rate is not None:
        raise HyojoError("--rate plans timing for TEXT; it cannot change the timing of --voicevox or --lab")
    read = text_to_morae(args.text) if args.text is not None else None
    if args.voicevox:
        timeline = timing.timing_from_voicevox(timing.read_voicevox_query(args.voicevox), args.fps,
                                               name=args.voicevox)
    elif args.lab:
        timeline = timing.read_lab(args.lab, args.fps, args.lab_units)
    else:
        rate = timing.MORAE_PER_SECOND_DEFAULT if args.rate is None else args.rate
        timeline = timing.plan_timing(read, rate, args.fps)
    result = {"text": args.text}
    if read is not None and imported and not timing.attach_spans(timeline, read):
        sys.stderr.write("morae: TEXT reads as %d morae but %s has %d; source spans index %s's own kana\n"
                         % (sum(m.kind != "pause" for m in read), imported,
                            sum(t.mora.kind != "pause" and not t.added for t in timeline.morae), imported))
        result["text_vowels"] = " ".join(vowels(read))
    result["rate"] = None if imported else (timing.MORAE_PER_SECOND_DEFAULT if args.rate is None else args.rate)
    result.update(timeline.to_dict())
    result["vowels"] = " ".join(vowels([t.mora for t in timeline.morae]))
    return result


def run(args):
    """Print the morae of args.text (or of an imported query/label file) as JSON on stdout."""
    print(json.dumps(build(args), indent=1, ensure_ascii=False))
