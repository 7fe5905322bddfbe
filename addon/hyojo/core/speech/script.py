"""Clip scripts: plain text (one utterance per line) and SRT subtitles, as a list of utterances.

Plain text, one utterance per line::

    # comments and blank lines are skipped
    0.5  だいがく            <- optional start time in seconds, then the text
    [expression smile_open 1.5]  <- show an expression for 1.5 s (eased in and out)
    アメリカ [smile 0.4]     <- optional tags: [smile S] smiles at strength S (0..1) while talking
    [rate 8] キネクト        <- [rate R] morae per second for this line

A line without a start time follows the previous utterance after ``GAP_SECONDS``.
SRT: each subtitle is spoken within its interval, starting at its start time.
"""
import re
from dataclasses import dataclass
from typing import List, Optional

from ..errors import HyojoError

GAP_SECONDS = 0.5
_EXPRESSION_LINE = re.compile(r"^\[expression\s+(\w+)(?:\s+([0-9.]+))?\]$")
_TAG = re.compile(r"\[(smile|rate)\s+([-+0-9.]+)\]")
_START = re.compile(r"^\s*(\d+(?:\.\d*)?)\s*s?\s+(.*)$")
_SRT_TIME = re.compile(r"(\d+):(\d\d):(\d\d)[,.](\d{1,3})\s*-->\s*(\d+):(\d\d):(\d\d)[,.](\d{1,3})")
_SRT_NEGATIVE = re.compile(r"-\s*\d+:\d\d:\d\d[,.]\d")  # a minus sign before a time
# Minutes and seconds of a time stamp run to 59; a start of a day or more is no subtitle.
_LONGEST_SECONDS = 24 * 3600.0


@dataclass
class Utterance:
    text: str
    start: Optional[float] = None  # seconds; None: after the previous one
    end: Optional[float] = None    # SRT: the end of its interval
    smile: float = 0.0
    rate: Optional[float] = None
    line: int = 0                  # where it came from, for messages
    expression: Optional[str] = None  # [expression NAME SECONDS]: show an expression, say nothing
    hold: float = 1.0


def _tags(text, where):
    smile, rate = 0.0, None
    for name, value in _TAG.findall(text):
        try:
            number = float(value)
        except ValueError:
            raise HyojoError("%s: [%s %s] needs a number" % (where, name, value)) from None
        if name == "smile":
            if not 0.0 <= number <= 1.0:
                raise HyojoError("%s: [smile %s] must be between 0 and 1" % (where, value))
            smile = number
        else:
            if not number > 0:
                raise HyojoError("%s: [rate %s] must be above 0" % (where, value))
            rate = number
    return _TAG.sub(" ", text).strip(), smile, rate


def _seconds(text, where, what):
    try:
        value = float(text)
    except ValueError:
        raise HyojoError("%s: %s %r is not a number of seconds" % (where, what, text)) from None
    if not 0 <= value <= _LONGEST_SECONDS:
        raise HyojoError("%s: %s %s s is out of range (0 to %g s)" % (where, what, text, _LONGEST_SECONDS))
    return value


def parse_text_script(text, name="script") -> List[Utterance]:
    out = []
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        where = "%s line %d" % (name, number)
        start = None
        m = _START.match(line)
        if m:
            start, line = _seconds(m.group(1), where, "start time"), m.group(2)
        held = _EXPRESSION_LINE.match(line.strip())
        if held:
            hold = _seconds(held.group(2), where, "expression length") if held.group(2) else 1.0
            out.append(Utterance(held.group(1), start, None, 0.0, None, number, held.group(1), hold))
            continue
        body, smile, rate = _tags(line, where)
        if not body:
            raise HyojoError("%s: nothing to say" % where)
        out.append(Utterance(body, start, None, smile, rate, number))
    return out


def parse_srt(text, name="subtitles") -> List[Utterance]:
    out = []
    blocks = re.split(r"\n\s*\n", text.replace("\r\n", "\n").strip())
    for block in blocks:
        lines = [l for l in block.splitlines() if l.strip()]
        if not lines:
            continue
        index = next((k for k, l in enumerate(lines) if _SRT_TIME.search(l)), None)
        if index is None:
            raise HyojoError("%s: subtitle block %r has no 'HH:MM:SS,mmm --> HH:MM:SS,mmm' line" % (name, lines[0]))
        if _SRT_NEGATIVE.search(lines[index]):
            raise HyojoError("%s: subtitle %r has a negative time" % (name, lines[index]))
        g = _SRT_TIME.search(lines[index]).groups()
        if any(int(x) > 59 for x in (g[1], g[2], g[5], g[6])):
            raise HyojoError("%s: subtitle %r has minutes or seconds past 59" % (name, lines[index]))
        t0 = int(g[0]) * 3600 + int(g[1]) * 60 + int(g[2]) + int(g[3].ljust(3, "0")) / 1000
        t1 = int(g[4]) * 3600 + int(g[5]) * 60 + int(g[6]) + int(g[7].ljust(3, "0")) / 1000
        if t1 > _LONGEST_SECONDS:
            raise HyojoError("%s: subtitle %r ends after %g hours" % (name, lines[index], _LONGEST_SECONDS / 3600))
        if t1 <= t0:
            raise HyojoError("%s: subtitle %r ends before it starts" % (name, lines[index]))
        body, smile, rate = _tags(" ".join(re.sub(r"<[^>]+>", "", l) for l in lines[index + 1:]),
                                  "%s subtitle %s" % (name, lines[0]))
        if body:
            out.append(Utterance(body, t0, t1, smile, rate, 0))
    return out


def read_script(path):
    try:
        with open(path, encoding="utf-8-sig") as f:
            text = f.read()
    except OSError as error:
        raise HyojoError("%s: cannot read the script (%s)" % (path, error.strerror)) from None
    except UnicodeDecodeError:
        raise HyojoError("%s: not a UTF-8 text file; save the script as UTF-8" % path) from None
    return parse_srt(text, path) if path.lower().endswith(".srt") else parse_text_script(text, path)
