"""hyojo.core.progress.RenderProgress: frames done, seconds a frame and time left, a line per
frame or per few seconds, on a clock the test moves."""
from hyojo.core.progress import RenderProgress, duration_text


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_a_line_says_frames_done_seconds_a_frame_and_time_left():
    clock = Clock()
    progress = RenderProgress(100, line_seconds=5.0, clock=clock)
    clock.now = 2.0
    assert progress.frame_done() == "frame 1/100, 2.0 s a frame, 3 min 18 s left"
    lines = []
    for _ in range(99):
        clock.now += 2.0
        lines.append(progress.frame_done())
    printed = [line for line in lines if line]
    # Every third frame (6 s >= 5 s) and the last one get a line.
    assert 30 <= len(printed) <= 35 and printed[-1] == "frame 100/100, 2.0 s a frame, 0 s left"
    assert progress.fraction == 1.0


def test_slow_frames_get_a_line_each():
    clock = Clock()
    progress = RenderProgress(3, line_seconds=5.0, clock=clock)
    lines = []
    for _ in range(3):
        clock.now += 12.0
        lines.append(progress.frame_done())
    assert lines == ["frame 1/3, 12.0 s a frame, 24 s left", "frame 2/3, 12.0 s a frame, 12 s left",
                     "frame 3/3, 12.0 s a frame, 0 s left"]


def test_durations_read_as_a_person_reads_them():
    assert [duration_text(s) for s in (0.4, 59, 194, 3725)] == ["0 s", "59 s", "3 min 14 s", "1 h 02 min"]
