"""Progress reporting for long work: a callback (fraction, text); the CLI prints it on stderr."""
import sys
import time

REDRAW_SECONDS = 0.05  # a terminal line redrawn faster than this flickers and slows a tight loop
LOG_STEPS = 10         # a log gets a line per tenth of the work (and per new stage)


class ProgressLine:
    """Rewrites one stderr line: 'build-model:  42% PCA'. In a log (not a terminal) it prints
    a line per new stage or per LOG_STEPS step, so logs stay readable."""

    def __init__(self, label, stream=None):
        self.label = label
        self.stream = stream or sys.stderr
        self.tty = getattr(self.stream, "isatty", lambda: False)()
        self.last_stage = None
        self.last_time = 0.0

    def __call__(self, fraction, text):
        now = time.monotonic()
        if self.tty:
            if now - self.last_time < REDRAW_SECONDS and fraction < 1.0:
                return
            self.stream.write("\r\033[K%s: %3d%% %s" % (self.label, round(100 * fraction), text))
            if fraction >= 1.0:
                self.stream.write("\n")
        else:
            stage = (text.split() or [""])[0], int(LOG_STEPS * fraction)
            if stage == self.last_stage:
                return
            self.last_stage = stage
            self.stream.write("%s: %3d%% %s\n" % (self.label, round(100 * fraction), text))
        self.stream.flush()
        self.last_time = now


def scaled(progress, lo, hi):
    """A callback that maps 0..1 of a sub-task into lo..hi of the caller's progress."""
    if progress is None:
        return None
    return lambda fraction, text: progress(lo + (hi - lo) * fraction, text)


RENDER_LINE_SECONDS = 5.0  # a render prints a line per frame, or per this many seconds when frames are quicker


class RenderProgress:
    """Frames done, seconds per frame and time left of a render: frame_done() after each frame
    returns the line to print ('frame 12/120, 1.8 s a frame, 3 min 14 s left') when one is due,
    else None. The first and the last frame always get a line."""

    def __init__(self, total, line_seconds=RENDER_LINE_SECONDS, clock=time.monotonic):
        self.total = max(1, int(total))
        self.done = 0
        self.line_seconds = line_seconds
        self.clock = clock
        self.started = clock()
        self.last_line = None

    def frame_done(self):
        self.done += 1
        now = self.clock()
        due = self.last_line is None or self.done >= self.total or now - self.last_line >= self.line_seconds
        if not due:
            return None
        self.last_line = now
        return self.text(now)

    @property
    def fraction(self):
        return min(1.0, self.done / self.total)

    def text(self, now=None):
        elapsed = (self.clock() if now is None else now) - self.started
        per_frame = elapsed / max(1, self.done)
        left = per_frame * (self.total - self.done)
        return "frame %d/%d, %.1f s a frame, %s left" % (self.done, self.total, per_frame, duration_text(left))


def duration_text(seconds):
    """'45 s', '3 min 14 s', '1 h 02 min': how long, as a person reads it."""
    seconds = int(round(max(0.0, seconds)))
    if seconds < 60:
        return "%d s" % seconds
    if seconds < 3600:
        return "%d min %02d s" % divmod(seconds, 60)
    return "%d h %02d min" % (seconds // 3600, seconds % 3600 // 60)
