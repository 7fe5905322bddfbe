"""bin/hyojo morae: text to morae with vowels, lip-closure flags and timing, printed as JSON."""
import json
import sys

from .core.errors import HyojoError
from . import cli_types

HELP = "read Japanese text into morae with vowels, closure flags and timing (JSON)"


def add_parser(subparsers):
    """Add the ``morae`` subcommand to an argparse subparsers object; returns its parser."""
    from .core.speech.dictionary import BY_NAME, DICTIONARIES
    from .core.speech.timing import MORAE_PER_SECOND_DEFAULT
    p = subparsers.add_parser("morae", help=HELP, description=HELP + ". Kanji need MeCab (Debian packages "
                              "mecab and %s); kana and romaji do not." % DICTIONARIES[0].package)
    p.add_argument("text", nargs="?", metavar="TEXT",
                   help="kana, romaji (Hepburn or kunrei) or kanji text; optional with --voicevox/--lab, "
                        "where it only supplies source spans")
    p.add_argument("--file", metavar="LINES.txt",
                   help="read every line of this file (UTF-8; - for stdin) and print one JSON object per line")
    p.add_argument("--spelling", action="store_true",
                   help="read kanji as their kana are written (映像 エイゾウ, as the paper spells its words) "
                        "instead of as said (エーゾー)")
    p.add_argument("--strict", action="store_true",
                   help="fail on a word no dictionary reads, instead of a fallback reading and a warning")
    p.add_argument("--dictionary", choices=sorted(BY_NAME), default=None,
                   help="MeCab dictionary (default: the first installed of %s)"
                        % ", ".join(d.name for d in DICTIONARIES))
    p.add_argument("--rate", type=cli_types.number(above=0, maximum=100), default=None,
                   help="morae per second for planned timing (default %g)" % MORAE_PER_SECOND_DEFAULT)
    p.add_argument("--fps", type=cli_types.number(above=0, maximum=240), default=24.0, help="frames per second (default 24)")
    source = p.add_mutually_exclusive_group()
    source.add_argument("--voicevox", metavar="Q.json", help="take timing from a VOICEVOX audio_query JSON file")
    source.add_argument("--lab", metavar="L.lab", help="take timing from a phoneme label file (seconds or 100 ns)")
    source.add_argument("--audio", metavar="LINE.wav",
                        help="find TEXT's morae in a recording of it (aligned to espeak-ng saying TEXT); "
                             "refused when the recording does not match")
    p.add_argument("--min-confidence", type=cli_types.number(minimum=0, maximum=1), default=None,
                   help="with --audio: refuse a worse match of recording and text (default 0.26)")
    p.add_argument("--lab-units", choices=("auto", "seconds", "100ns"), default="auto",
                   help="time units of --lab (default: detect)")
    p.set_defaults(run=run)
    return p


def _options(args):
    from .core.speech.kana import Options
    return Options(spelling=args.spelling, dictionary=args.dictionary, strict=args.strict)


def build(args):
    """The JSON-ready result for parsed arguments (run() prints it)."""
    from .core.speech import timing
    from .core.speech.morae import texts_to_morae, vowels
    imported = args.voicevox or args.lab
    if args.text is None and not imported:
        raise HyojoError("give TEXT to read, or --voicevox Q.json / --lab L.lab to import timing"
                         + (" (--audio finds TEXT in the recording: it needs TEXT)" if args.audio else ""))
    if (imported or args.audio) and args.rate is not None:
        raise HyojoError("--rate plans timing for TEXT; it cannot change the timing of --voicevox, --lab or --audio")
    read, warnings = texts_to_morae([args.text], _options(args))[0] if args.text is not None else (None, [])
    if args.audio:
        from .core.speech.recording import MIN_CONFIDENCE, align_wav
        timeline, report = align_wav(args.audio, read, args.fps,
                                     MIN_CONFIDENCE if args.min_confidence is None else args.min_confidence)
        result = {"text": args.text, "warnings": [w.to_dict() for w in warnings], "rate": None,
                  "audio": args.audio, "alignment": report}
        result.update(timeline.to_dict())
        result["vowels"] = " ".join(vowels(read))
        return result
    if args.voicevox:
        timeline = timing.timing_from_voicevox(timing.read_voicevox_query(args.voicevox), args.fps,
                                               name=args.voicevox)
    elif args.lab:
        timeline = timing.read_lab(args.lab, args.fps, args.lab_units)
    else:
        rate = timing.MORAE_PER_SECOND_DEFAULT if args.rate is None else args.rate
        timeline = timing.plan_timing(read, rate, args.fps)
    result = {"text": args.text, "warnings": [w.to_dict() for w in warnings]}
    if read is not None and imported and not timing.attach_spans(timeline, read):
        sys.stderr.write("morae: TEXT reads as %d morae but %s has %d; source spans index %s's own kana\n"
                         % (sum(not m.is_pause for m in read), imported,
                            sum(not t.mora.is_pause and not t.added for t in timeline.morae), imported))
        result["text_vowels"] = " ".join(vowels(read))
    result["rate"] = None if imported else (timing.MORAE_PER_SECOND_DEFAULT if args.rate is None else args.rate)
    result.update(timeline.to_dict())
    result["vowels"] = " ".join(vowels([t.mora for t in timeline.morae]))
    return result


def build_lines(args, lines):
    """One JSON-ready result per line, all read in one MeCab call (the batch's speed comes from
    paying MeCab's start-up once). A line that fails in --strict mode gets an "error" instead."""
    from .core.speech import timing
    from .core.speech.morae import texts_to_morae, vowels
    if args.text is not None or args.voicevox or args.lab or args.audio:
        raise HyojoError("--file reads its own lines; it takes no TEXT, --voicevox, --lab or --audio")
    rate = timing.MORAE_PER_SECOND_DEFAULT if args.rate is None else args.rate
    options = _options(args)
    try:
        read = texts_to_morae(lines, options)
    except HyojoError:
        if not options.strict:
            raise
        read = [_read_one(line, options) for line in lines]  # find the lines that fail, keep the rest
    out = []
    for number, (line, item) in enumerate(zip(lines, read), 1):
        if isinstance(item, HyojoError):
            out.append({"line": number, "text": line, "error": str(item)})
            continue
        morae, warnings = item
        result = {"line": number, "text": line, "warnings": [w.to_dict() for w in warnings], "rate": rate}
        result.update(timing.plan_timing(morae, rate, args.fps).to_dict())
        result["vowels"] = " ".join(vowels(morae))
        out.append(result)
    return out


def _read_one(line, options):
    from .core.speech.morae import texts_to_morae
    try:
        return texts_to_morae([line], options)[0]
    except HyojoError as error:
        return error


def _file_lines(path):
    if path == "-":
        return sys.stdin.read().splitlines()
    try:
        with open(path, encoding="utf-8-sig") as f:
            return f.read().splitlines()
    except OSError as error:
        raise HyojoError("%s: cannot read the lines to read (%s)" % (path, error.strerror)) from None


def run(args):
    """Print the morae of args.text (or of an imported query/label file) as JSON on stdout; with
    --file, one compact JSON object per input line. Reading warnings also go to stderr."""
    if args.file:
        results = build_lines(args, _file_lines(args.file))
        for result in results:
            for w in result.get("warnings", []):
                sys.stderr.write("morae: line %d: %r at position %d: %s\n"
                                 % (result["line"], w["word"], w["start"], w["message"]))
        sys.stdout.write("".join(json.dumps(r, ensure_ascii=False) + "\n" for r in results))
        return
    result = build(args)
    for w in result["warnings"]:
        sys.stderr.write("morae: %r at position %d: %s\n" % (w["word"], w["start"], w["message"]))
    print(json.dumps(result, indent=1, ensure_ascii=False))
