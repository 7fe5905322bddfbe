"""hyojo.core.speech.captions: the word over its utterance, each mora from half-way after the
previous mouth target to half-way before the next, no caption for a held expression."""
from hyojo.core.speech.captions import captions, captions_at


def test_words_span_their_utterance_and_morae_split_it_at_midpoints():
    results = [{"label": "あまい", "start_frame": 1, "end_frame": 30, "mora_frames": [(6, "あ"), (14, "ま"), (22, "い")]},
               {"label": "smile_open", "start_frame": 40, "end_frame": 70, "mora_frames": []}]
    shown = captions(results)
    assert [(c.kind, c.text, c.first, c.last) for c in shown] == [
        ("word", "あまい", 1, 30), ("mora", "あ", 1, 9), ("mora", "ま", 10, 17), ("mora", "い", 18, 30)]
    for frame in range(1, 31):  # one word and exactly one mora on every frame of the utterance
        assert sorted(c.kind for c in captions_at(shown, frame)) == ["mora", "word"]
    assert captions_at(shown, 50) == []
