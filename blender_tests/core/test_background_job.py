"""hyojo.core.background_job: a separate process's progress lines read while it runs, its error
line kept, and a cancel that stops it, with plain Python processes standing in for Blender."""
import sys
import time

import pytest

from hyojo.core.background_job import BackgroundJob, progress_line
from hyojo.core.errors import HyojoError

COUNTING = ("import sys, time\n"
            "for k in range(1, {n} + 1):\n"
            "    print({line!r} % (k, {n}), flush=True)\n"
            "    time.sleep({pause})\n")


def counting(n, pause):
    return [sys.executable, "-c", COUNTING.format(n=n, pause=pause, line=progress_line(0, 0)
                                                  .replace("0 0", "%d %d") + "frame")]


def test_progress_reaches_the_end_and_wait_reports_it():
    seen = []
    job = BackgroundJob(counting(5, 0.05))
    job.wait(lambda fraction, text: seen.append(fraction), poll_seconds=0.02)
    assert job.poll() == 0 and (job.done, job.total) == (5, 5) and job.fraction == 1.0
    assert seen and seen == sorted(seen)


def test_a_failing_job_names_its_error_line():
    job = BackgroundJob([sys.executable, "-c", "import sys; sys.stderr.write('render: error: no camera\\n'); "
                                               "sys.exit(2)"], what="clip render")
    with pytest.raises(HyojoError, match="clip render failed .exit 2.: no camera"):
        job.wait()


def test_cancel_stops_a_running_job():
    job = BackgroundJob(counting(1000, 0.05))
    deadline = time.monotonic() + 20
    while job.done == 0 and time.monotonic() < deadline:
        time.sleep(0.02)
    assert job.done >= 1 and job.poll() is None
    started = time.monotonic()
    job.cancel()
    assert job.poll() is not None and time.monotonic() - started < 6
    assert job.done < 1000
    with pytest.raises(HyojoError, match="cancelled"):
        job.check()
