"""MeCab and its dictionaries: words with their spelled reading, their pronunciation and part of speech.

Several Debian dictionaries can be installed side by side, and installing one may switch the system
default (`/var/lib/mecab/dic/debian`) to a dictionary with other fields, so MeCab is always started
with an explicit ``-d`` and each dictionary's own field numbers. The preference order is measured
on the JSUT basic5000 kana (docs/speech.md): UniDic reads the most sentences as said.
"""
import os
import subprocess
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

    @property
    def path(self):
        return os.path.join(DICTIONARY_ROOT, self.folder)

    def installed(self):
        return os.path.exists(os.path.join(self.path, "sys.dic"))


DICTIONARIES = (
    Dictionary("unidic", "unidic-mecab", "unidic", 20, 9, "名詞,数詞", "接尾辞,名詞的,助数詞", 14),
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
        fields += ["", "", ""]
        spelled, said = ((_to_katakana(f) if f not in ("*", "") else "") for f in fields[2:4])
        words.append(Word(surface, spelled, said or spelled, pos, fields[4]))
    return out


def run(sentences, dictionary=None, mecab=None):
    """Run MeCab once over several strings; per string its list of Word."""
    command = [mecab or MECAB]
    if dictionary is not None:
        command += ["-d", dictionary.path]
        fields = "%%m\\t%%f[0],%%f[1],%%f[2]\\t%%f[%d]\\t%%f[%d]" % (dictionary.spelled, dictionary.said)
        fields += ("\\t%%f[%d]\\n" % dictionary.initial) if dictionary.initial >= 0 else "\\n"
    else:
        fields = "%m\\t%f[0],%f[1],%f[2]\\t%f[7]\\t%f[8]\\n"
    # -O "": the dictionary's own output-format-type (UniDic sets one) would override -F
    command += ["-O", "", "-F", fields, "-U", "%m\\t\\t\\t\\n", "-E", "EOS\\n", "-B", ""]
    try:
        result = subprocess.run(command, input="\n".join(sentences) + "\n", capture_output=True,
                                text=True, encoding="utf-8", timeout=MECAB_TIMEOUT_SECONDS)
    except (FileNotFoundError, PermissionError):
        raise HyojoError("reading kanji needs the `%s` program, which was not found: %s"
                         % (command[0], INSTALL)) from None
    except subprocess.TimeoutExpired:
        raise HyojoError("MeCab did not answer within %d s while reading %r"
                         % (MECAB_TIMEOUT_SECONDS, sentences[0][:40])) from None
    lines = result.stdout.splitlines()
    # MeCab exits 0 even without a dictionary, so trust only complete output.
    if result.returncode != 0 or lines.count("EOS") != len(sentences):
        detail = (result.stderr.strip().splitlines() or ["no output"])[0]
        raise HyojoError("MeCab could not read the text (%s): %s" % (detail, INSTALL))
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
