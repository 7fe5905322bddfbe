"""A few tasks at a time on worker threads, their reports handed back to the calling thread.

Progress callbacks (Blender's progress bar among them) must only be called from the thread that
asked for the work, so the workers never call them: each task gets a `report(item)` function, and
`run_reporting` yields every item in the calling thread as it arrives. The native calls the tasks
make release the GIL, so the threads really run at once.
"""
import os
import queue
import threading
from concurrent.futures import ThreadPoolExecutor


def available_cores():
    """The cores this process may run on (its CPU affinity where the OS tells it)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


class _Stopped(Exception):
    """Raised inside a task by report() once the caller has given up (an error or an interrupt)."""


def run_reporting(tasks, jobs):
    """Run every task(report) on up to `jobs` threads and yield what they report, as they report it.
    A task's exception is raised here; the others then stop at their next report (a running step
    finishes first) and tasks not yet started do not start."""
    events = queue.Queue()
    stop = threading.Event()

    def report(item):
        if stop.is_set():
            raise _Stopped
        events.put(("item", item))

    def run(task):
        try:
            if not stop.is_set():
                task(report)
        except _Stopped:
            pass
        except BaseException as exc:  # handed to the calling thread, which raises it
            stop.set()
            events.put(("error", exc))
        finally:
            events.put(("done", None))

    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for task in tasks:
            pool.submit(run, task)
        running = len(tasks)
        try:
            while running:
                kind, value = events.get()
                if kind == "done":
                    running -= 1
                elif kind == "error":
                    raise value
                else:
                    yield value
        finally:
            stop.set()
