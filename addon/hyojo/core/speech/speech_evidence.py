"""The speech numbers the evaluation report carries beside the face observers: how well text is
read as said (the measurement of `make bench-reading`, with the default dictionary), and how well
morae are aligned to a recording (read from the alignment benchmark's JSON when one is given).

Either part can be missing on a machine (no MeCab dictionary, no corpus, no alignment results);
it is then reported as unavailable with the reason, never as a number.
"""
import json
import os

from ..errors import HyojoError
from . import dictionary
from .kana import Options
from .reading_eval import read_corpus, score

ALIGNMENT_MISSING = ("no alignment results given: the mora-boundary error on synthetic recordings comes "
                     "from the lip-sync-to-a-recording benchmark (pass its JSON with --alignment FILE)")


def reading_numbers(corpus_path, limit=None):
    """Mora error rate, sentence accuracy and lip-closure recall/precision of reading the corpus
    as said with the best installed dictionary, or {"available": False, "reason": ...}."""
    if not corpus_path or not os.path.exists(corpus_path):
        return {"available": False, "reason": "reading corpus not found: %s" % corpus_path}
    chosen = dictionary.choose()
    if chosen is None:
        return {"available": False, "reason": "no MeCab dictionary installed: " + dictionary.INSTALL}
    sentences = read_corpus(corpus_path, limit)
    try:
        result = score(sentences, Options(dictionary=chosen.name)).to_dict()
    except HyojoError as error:  # e.g. the dictionary is there but the mecab program is not
        return {"available": False, "reason": str(error)}
    result.update({"available": True, "corpus": os.path.basename(os.path.dirname(corpus_path)),
                   "dictionary": chosen.name, "mode": "said"})
    return result


def alignment_numbers(path):
    """The alignment benchmark's results (a JSON object, e.g. median and 95th-percentile mora-boundary
    error in ms per test-signal condition), or {"available": False, "reason": ...} without one."""
    if not path:
        return {"available": False, "reason": ALIGNMENT_MISSING}
    try:
        with open(path, encoding="utf-8") as f:
            results = json.load(f)
    except OSError as error:
        raise HyojoError("--alignment %s: cannot read it (%s)" % (path, error.strerror)) from None
    except ValueError as error:
        raise HyojoError("--alignment %s: not JSON (%s)" % (path, error)) from None
    if not isinstance(results, dict):
        raise HyojoError("--alignment %s: expected a JSON object of results, got %s" % (path, type(results).__name__))
    return {"available": True, "source": os.path.abspath(path), **results}


def speech_numbers(corpus_path, alignment_path=None, reading_limit=None):
    return {"reading": reading_numbers(corpus_path, reading_limit), "alignment": alignment_numbers(alignment_path)}
