"""MeCab and its dictionaries: words with their spelled reading, their pronunciation and part of speech.

Several Debian dictionaries can be installed side by side, and installing one may switch the system
default (`/var/lib/mecab/dic/debian`) to a dictionary with other fields, so MeCab is always started
with an explicit ``-d`` and each dictionary's own field numbers. The preference order is measured
on the JSUT basic5000 kana (docs/speech.md): UniDic reads the most sentences as said.
"""
import atexit
import os
import select
import subprocess
import threading
import time
from dataclasses import dataclass

from ..errors import HyojoError

MECAB = "mecab"
# A whole script's kanji are read in one MeCab call, which takes well under a second; a minute
# means the program hangs (waiting on a dictionary prompt, say), not that the text is long.
MECAB_TIMEOUT_SECONDS = 60
DICTIONARY_ROOT = "/var/lib/mecab/dic"
KANJIDIC = "/usr/share/edict/kanjidic"


@dataclass(frozen=True)
class Dictionary:
    """Where a MeCab dictionary lives and which feature fields hold what."""
    name: str
    package: str
    folder: str
    spelled: int   # feature index of the reading as kana write it (映像 エイゾウ)
    said: int      # feature index of the pronunciation (映像 エーゾー, particle は ワ)
    numeral: str   # part of speech (first two fields) of numerals
    counter: str   # part of speech prefix of counters
    initial: int = -1  # feature index of the initial's form (UniDic iForm: 濁音形 for 川 ガワ), -1: none
    # feature index of how the initial changes inside a compound (UniDic iType: カ濁 for 会社, which
    # is ガイシャ in 子会社), -1: none
    initial_type: int = -1
    origin: int = -1  # feature index of the word's origin (UniDic goshu: 和 native, 漢 Sino-Japanese), -1: none

    @property
    def path(self):
        return os.path.join(DICTIONARY_ROOT, self.folder)

    def installed(self):
        return os.path.exists(os.path.join(self.path, "sys.dic"))


DICTIONARIES = (
    Dictionary("unidic", "unidic-mecab", "unidic", 20, 9, "名詞,数詞", "接尾辞,名詞的,助数詞", 14, 13, 12),
    Dictionary("naist-jdic", "mecab-naist-jdic", "naist-jdic", 7, 8, "名詞,数", "名詞,接尾,助数詞"),
    Dictionary("ipadic", "mecab-ipadic-utf8", "ipadic-utf8", 7, 8, "名詞,数", "名詞,接尾,助数詞"),
)
BY_NAME = {d.name: d for d in DICTIONARIES}
INSTALL = ("install the Debian packages `mecab` and `%s` (sudo apt-get install mecab %s), "
           "or write the text in kana" % (DICTIONARIES[0].package, DICTIONARIES[0].package))


@dataclass
class Word:
    """One MeCab word: its surface, kana as spelled and as said ('' when unknown), part of speech."""
    surface: str
    spelled: str
    said: str
    pos: str
    initial: str = ""  # how the first kana is changed: 濁音形 (voiced, as in a compound), 半濁音形, or ''
    initial_type: str = ""  # how it may change in a compound: カ濁 (voiced), ハ混合 (either), or ''
    origin: str = ""  # 和 (native), 漢 (Sino-Japanese), 外 (loan), 混 (mixed), or ''


def installed_dictionaries():
    return [d for d in DICTIONARIES if d.installed()]


def choose(name=None):
    """The dictionary to read with: ``name`` if given (it must be installed), else the best installed.
    None when none is installed: MeCab then runs with its default and ``run`` names what to install."""
    if name:
        if name not in BY_NAME:
            raise HyojoError("unknown dictionary %r; choose one of %s" % (name, ", ".join(BY_NAME)))
        if not BY_NAME[name].installed():
            raise HyojoError("the MeCab dictionary %r is not installed (sudo apt-get install %s)"
                             % (name, BY_NAME[name].package))
        return BY_NAME[name]
    found = installed_dictionaries()
    return found[0] if found else None


def _to_katakana(text):
    return "".join(chr(ord(c) + 0x60) if "\u3041" <= c <= "\u3096" else c for c in text)


def _parse(lines, dictionary):
    out, words = [], []
    for line in lines:
        if line == "EOS":
            out.append(words)
            words = []
            continue
        fields = line.split("\t")
        surface, pos = fields[0], fields[1] if len(fields) > 1 else ""
        fields += ["", "", "", "", ""]
        spelled, said = ((_to_katakana(f) if f not in ("*", "") else "") for f in fields[2:4])
        words.append(Word(surface, spelled, said or spelled, pos, fields[4], fields[5], fields[6]))
    return out


class _MecabProcess:
    """One MeCab kept running per command line. Starting MeCab and loading UniDic takes ~25 ms, which
    every short line keyed in Blender paid again; a line through the open pipe costs well under 1 ms.
    MeCab answers each input line with its words and an EOS line, flushed at once."""

    def __init__(self, command):
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE)
        self.pending = b""
        self.lock = threading.Lock()

    def read(self, sentences):
        """The output lines for `sentences` (none may hold a newline), up to each one's EOS."""
        deadline = time.monotonic() + MECAB_TIMEOUT_SECONDS
        lines = []
        with self.lock:
            for sentence in sentences:
                try:
                    self.process.stdin.write(sentence.encode("utf-8") + b"\n")
                    self.process.stdin.flush()
                except BrokenPipeError:
                    raise EOFError(self._stderr()) from None
                lines += self._until_eos(deadline)
        return lines

    def _until_eos(self, deadline):
        lines = []
        while True:
            end = self.pending.find(b"\n")
            if end >= 0:
                line = self.pending[:end].decode("utf-8", "replace")
                self.pending = self.pending[end + 1:]
                lines.append(line)
                if line == "EOS":
                    return lines
                continue
            ready, _, _ = select.select([self.process.stdout], [], [], max(0.0, deadline - time.monotonic()))
            if not ready:
                raise TimeoutError()
            chunk = os.read(self.process.stdout.fileno(), 1 << 16)
            if not chunk:
                raise EOFError(self._stderr())
            self.pending += chunk

    def _stderr(self):
        self.process.wait(timeout=MECAB_TIMEOUT_SECONDS)
        return (self.process.stderr.read().decode("utf-8", "replace").strip().splitlines() or ["no output"])[0]

    def close(self):
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()


_PROCESSES = {}
_PROCESSES_LOCK = threading.Lock()


def _process(command):
    with _PROCESSES_LOCK:
        process = _PROCESSES.get(command)
        if process is None or process.process.poll() is not None:
            process = _PROCESSES[command] = _MecabProcess(list(command))
        return process


@atexit.register
def _close_all():
    with _PROCESSES_LOCK:
        processes = list(_PROCESSES.values())
        _PROCESSES.clear()
    for process in processes:
        process.close()


def _forget(command):
    with _PROCESSES_LOCK:
        process = _PROCESSES.pop(command, None)
    if process is not None:
        process.close()


def run(sentences, dictionary=None, mecab=None):
    """Read several strings (no newlines inside) with MeCab; per string its list of Word."""
    command = [mecab or MECAB]
    if dictionary is not None:
        command += ["-d", dictionary.path]
        fields = "%%m\\t%%f[0],%%f[1],%%f[2]\\t%%f[%d]\\t%%f[%d]" % (dictionary.spelled, dictionary.said)
        for extra in (dictionary.initial, dictionary.initial_type, dictionary.origin):
            fields += ("\\t%%f[%d]" % extra) if extra >= 0 else ""
        fields += "\\n"
    else:
        fields = "%m\\t%f[0],%f[1],%f[2]\\t%f[7]\\t%f[8]\\n"
    # -O "": the dictionary's own output-format-type (UniDic sets one) would override -F
    command += ["-O", "", "-F", fields, "-U", "%m\\t\\t\\t\\n", "-E", "EOS\\n", "-B", ""]
    try:
        lines = _process(tuple(command)).read(sentences)
    except (FileNotFoundError, PermissionError):
        raise HyojoError("reading kanji needs the `%s` program, which was not found: %s"
                         % (command[0], INSTALL)) from None
    except TimeoutError:
        _forget(tuple(command))
        raise HyojoError("MeCab did not answer within %d s while reading %r"
                         % (MECAB_TIMEOUT_SECONDS, sentences[0][:40])) from None
    except EOFError as error:
        # MeCab exits at once (yet with status 0) when it has no dictionary.
        _forget(tuple(command))
        raise HyojoError("MeCab could not read the text (%s): %s" % (str(error) or "no output", INSTALL)) from None
    return _parse(lines, dictionary)


_KANJIDIC_CACHE = {}


def kanji_readings(path=KANJIDIC):
    """kanji -> its first on reading in katakana (else its first kun reading), from KANJIDIC;
    {} when the file is not installed."""
    if path in _KANJIDIC_CACHE:
        return _KANJIDIC_CACHE[path]
    table = {}
    try:
        with open(path, encoding="euc_jp", errors="replace") as f:
            for line in f:
                if line.startswith("#"):
                    continue
                table.setdefault(line[0], _first_reading(line.split()[1:]))
    except OSError:
        pass
    _KANJIDIC_CACHE[path] = table
    return table


def _first_reading(fields):
    """The first katakana field (an on reading), else the first hiragana one without its okurigana."""
    on = [f for f in fields if "\u30a1" <= f[0] <= "\u30fa"]
    kun = [f for f in fields if "\u3041" <= f[0] <= "\u3096"]
    if on:
        return on[0].replace("-", "")
    if kun:
        return _to_katakana(kun[0].split(".")[0].replace("-", ""))
    return ""
