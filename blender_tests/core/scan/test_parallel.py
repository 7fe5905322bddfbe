"""hyojo.core.scan.parallel: tasks on worker threads, their reports and errors handed to the caller."""
import pytest

from hyojo.core.scan.parallel import run_reporting


def test_a_task_error_reaches_the_caller_and_stops_the_rest():
    started = []

    def fails(report):
        started.append("fails")
        report(1)
        raise ValueError("broken scan reader")

    def later(report):
        started.append("later")
        report(2)

    with pytest.raises(ValueError, match="broken scan reader"):
        list(run_reporting([fails] + [later] * 5, jobs=1))
    assert started == ["fails"]
