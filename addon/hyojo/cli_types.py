"""bin/hyojo's argument checks: one-line usage errors and number types that refuse NaN, inf and
out-of-range values before any work starts (argparse's own int/float take "nan" and "-1")."""
import argparse
import math
import os
import sys

from .core.errors import HyojoError

USAGE_EXIT = 2  # the command line itself is wrong
DATA_EXIT = 1   # a file or value it names is wrong


class UsageError(HyojoError):
    """A wrong combination of options: exit code 2, like argparse's own errors."""


class OneLineParser(argparse.ArgumentParser):
    """argparse, but an error is the single line ``hyojo COMMAND: error: ...`` (no usage block)."""

    def error(self, message):
        sys.stderr.write("%s: error: %s (see %s --help)\n" % (self.prog, message, self.prog))
        sys.exit(USAGE_EXIT)


def _number(kind, text):
    try:
        value = kind(text)
    except ValueError:
        raise argparse.ArgumentTypeError("%r is not %s" % (text, "a whole number" if kind is int else "a number"))
    if kind is float and not math.isfinite(value):
        raise argparse.ArgumentTypeError("%r is not a finite number" % text)
    return value


def number(kind=float, minimum=None, maximum=None, above=None):
    """An argparse type: ``kind`` (int or float), finite, within [minimum, maximum], and > above."""
    def parse(text):
        value = _number(kind, text)
        if above is not None and not value > above:
            raise argparse.ArgumentTypeError("%s must be above %g" % (text, above))
        if minimum is not None and value < minimum:
            raise argparse.ArgumentTypeError("%s must be at least %g" % (text, minimum))
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError("%s must be at most %g" % (text, maximum))
        return value
    parse.__name__ = "%s value" % kind.__name__  # argparse names the type in its message
    return parse


def resolution(text):
    """WIDTHxHEIGHT in pixels, each 16 to 16384 (Blender's render limits are wider; no clip is)."""
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() for p in parts) or not all(16 <= int(p) <= 16384 for p in parts):
        raise argparse.ArgumentTypeError("%r must be WIDTHxHEIGHT with each side 16 to 16384, e.g. 960x720" % text)
    return text


def output_folder(path, flag):
    """A folder the command may write into: refused when a file has that name."""
    if path and os.path.exists(path) and not os.path.isdir(path):
        raise UsageError("%s %s is a file; give a folder" % (flag, path))
    return path
