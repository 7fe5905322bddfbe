"""A long job in a separate process (a headless Blender), watched without blocking: its progress
lines are read on a thread, it can be cancelled, and its error line is kept for the report.

The job prints ``hyojo-progress DONE TOTAL TEXT`` lines on stdout and ``error: ...`` on stderr."""
import subprocess
import threading

from .errors import HyojoError

PROGRESS_PREFIX = "hyojo-progress "
CANCEL_WAIT_SECONDS = 5.0   # after asking the process to stop, how long before it is killed


def progress_line(done, total, text=""):
    """The line a job prints for progress (the parent parses it back with BackgroundJob)."""
    return "%s%d %d %s" % (PROGRESS_PREFIX, done, total, text)


class BackgroundJob:
    """Runs `command`; done/total/text follow its progress lines, poll() says whether it ended."""

    def __init__(self, command, what="job"):
        self.what = what
        self.done, self.total, self.text = 0, 0, "starting"
        self.errors = []
        self.cancelled = False
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                        encoding="utf-8", errors="replace")
        self._threads = [threading.Thread(target=self._read, args=(stream,), daemon=True)
                         for stream in (self.process.stdout, self.process.stderr)]
        for thread in self._threads:
            thread.start()

    def _read(self, stream):
        for line in stream:
            line = line.rstrip("\n")
            if line.startswith(PROGRESS_PREFIX):
                done, total, text = (line[len(PROGRESS_PREFIX):].split(" ", 2) + [""])[:3]
                self.done, self.total, self.text = int(done), int(total), text
            elif "error:" in line:
                self.errors.append(line.split("error:", 1)[1].strip())

    @property
    def fraction(self):
        return self.done / self.total if self.total else 0.0

    def poll(self):
        """None while the job runs, else its exit code."""
        return self.process.poll()

    def cancel(self):
        """Stops the job (terminate, then kill if it does not stop) and waits for it."""
        self.cancelled = True
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(CANCEL_WAIT_SECONDS)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self._join()

    def _join(self):
        for thread in self._threads:
            thread.join(CANCEL_WAIT_SECONDS)

    def wait(self, progress=None, poll_seconds=0.2):
        """Blocks until the job ends, calling progress(fraction, text) as it goes; raises HyojoError
        with the job's own error line when it fails."""
        while True:
            try:
                self.process.wait(poll_seconds)
                break
            except subprocess.TimeoutExpired:
                if progress is not None:
                    progress(self.fraction, self.text)
        self._join()
        self.check()

    def check(self):
        """Raises HyojoError when the ended job failed (or was cancelled)."""
        code = self.process.returncode
        if self.cancelled:
            raise HyojoError("the %s was cancelled" % self.what)
        if code:
            raise HyojoError("the %s failed (exit %d): %s" % (self.what, code, "; ".join(self.errors)
                                                               or "see the console"))
