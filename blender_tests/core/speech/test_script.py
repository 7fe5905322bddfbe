"""hyojo.core.speech.script: clip scripts (plain text, one utterance a line) and SRT subtitles parsed
into utterances, with errors that name the file and the line or subtitle."""
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.speech.script import GAP_SECONDS, Utterance, parse_srt, parse_text_script, read_script

SCRIPT = """\
# a clip: comments and blank lines are skipped

0.5  だいがく
アメリカ [smile 0.4]
[rate 8] キネクト
2.5s ソビエト [smile 1] [rate 5.5]
[expression smile_open 1.5]
3 [expression a]
"""


def test_text_script_lines_times_and_tags():
    lines = parse_text_script(SCRIPT, "clip.txt")
    assert lines == [
        Utterance("だいがく", start=0.5, line=3),
        Utterance("アメリカ", smile=0.4, line=4),
        Utterance("キネクト", rate=8.0, line=5),
        Utterance("ソビエト", start=2.5, smile=1.0, rate=5.5, line=6),
        Utterance("smile_open", line=7, expression="smile_open", hold=1.5),
        Utterance("a", start=3.0, line=8, expression="a", hold=1.0),
    ]
    assert GAP_SECONDS > 0  # what a line without a start time waits after the one before


@pytest.mark.parametrize("text, message", [
    ("アメ\n\n[smile 2]  イタリア\n", r"clip.txt line 3: \[smile 2\] must be between 0 and 1"),
    ("# only\n[rate 0] アメ\n", r"clip.txt line 2: \[rate 0\] must be above 0"),
    ("アメ\n[rate 1..2] アメ\n", r"clip.txt line 2: \[rate 1..2\] needs a number"),
    ("アメ\n1.5 [smile 0.5]\n", r"clip.txt line 2: nothing to say"),
])
def test_text_script_errors_name_the_line(text, message):
    with pytest.raises(HyojoError, match=message):
        parse_text_script(text, "clip.txt")


SRT = """\
1
00:00:01,000 --> 00:00:02,500
<i>だいがく</i>

2
00:00:03.2 --> 00:00:04,000
アメリカ [smile 0.3]
イタリア

"""


def test_srt_subtitles_are_spoken_within_their_intervals():
    first, second = parse_srt(SRT.replace("\n", "\r\n"), "subs.srt")
    assert first == Utterance("だいがく", start=1.0, end=2.5)    # markup is not spoken
    # a subtitle's lines are one utterance, a word gap between them; its tags apply to all of it
    assert second.text.split() == ["アメリカ", "イタリア"]
    assert (second.start, second.end, second.smile, second.rate) == (3.2, 4.0, 0.3, None)


@pytest.mark.parametrize("text, message", [
    ("1\nだいがく\n", r"subs.srt: subtitle block '1' has no 'HH:MM:SS,mmm --> HH:MM:SS,mmm' line"),
    ("7\n00:00:02,000 --> 00:00:01,000\nアメ\n", r"subs.srt: subtitle '00:00:02,000 --> 00:00:01,000' ends before"),
    ("7\n00:00:01,000 --> 00:00:02,000\nアメ [smile 3]\n", r"subs.srt subtitle 7: \[smile 3\] must be between"),
])
def test_srt_errors_name_the_subtitle(text, message):
    with pytest.raises(HyojoError, match=message):
        parse_srt(text, "subs.srt")


def test_read_script_by_extension(tmp_path):
    text = tmp_path / "clip.txt"
    text.write_text("\ufeff0.5 アメ\n", encoding="utf-8")   # a byte-order mark is not part of the first line
    assert read_script(str(text)) == [Utterance("アメ", start=0.5, line=1)]
    srt = tmp_path / "clip.SRT"
    srt.write_text(SRT, encoding="utf-8")
    assert [u.start for u in read_script(str(srt))] == [1.0, 3.2]
    with pytest.raises(HyojoError, match=r"missing.txt: cannot read the script"):
        read_script(str(tmp_path / "missing.txt"))
