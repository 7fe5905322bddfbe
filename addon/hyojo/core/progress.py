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
