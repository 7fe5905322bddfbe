"""Captions of keyed speech: which word and which mora to show on which frames.

A word is shown over its whole utterance; each mora from half-way after the previous mora's mouth
target to half-way before the next one's (the first from the utterance's start, the last to its
end), so the mora on screen is the one the mouth is shaping."""
from dataclasses import dataclass


@dataclass(frozen=True)
class Caption:
    kind: str     # "word" or "mora"
    text: str
    first: int    # first frame shown
    last: int     # last frame shown (inclusive)


def captions(results):
    """Captions for the speech results of hyojo.api's animate_* functions (dicts with label,
    start_frame, end_frame and mora_frames [(frame, kana)]), word captions first; an utterance
    without morae (a held expression) has none."""
    words, morae = [], []
    for r in results:
        if not r.get("mora_frames"):
            continue  # a held expression, no word to show
        first, last = int(r["start_frame"]), int(r["end_frame"])
        words.append(Caption("word", str(r["label"]), first, last))
        peaks = sorted((int(f), kana) for f, kana in r.get("mora_frames", ()))
        for k, (frame, kana) in enumerate(peaks):
            begin = first if k == 0 else (peaks[k - 1][0] + frame + 1) // 2
            end = last if k == len(peaks) - 1 else (frame + peaks[k + 1][0] + 1) // 2 - 1
            if end >= begin:
                morae.append(Caption("mora", kana, begin, end))
    return words + morae


def captions_at(caption_list, frame):
    """The captions shown on `frame`."""
    return [c for c in caption_list if c.first <= frame <= c.last]
