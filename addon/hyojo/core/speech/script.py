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
            start, line = float(m.group(1)), m.group(2)
        held = _EXPRESSION_LINE.match(line.strip())
        if held:
            out.append(Utterance(held.group(1), start, None, 0.0, None, number, held.group(1),
                                 float(held.group(2) or 1.0)))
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
        g = _SRT_TIME.search(lines[index]).groups()
        t0 = int(g[0]) * 3600 + int(g[1]) * 60 + int(g[2]) + int(g[3].ljust(3, "0")) / 1000
        t1 = int(g[4]) * 3600 + int(g[5]) * 60 + int(g[6]) + int(g[7].ljust(3, "0")) / 1000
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
    return parse_srt(text, path) if path.lower().endswith(".srt") else parse_text_script(text, path)
