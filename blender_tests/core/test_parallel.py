"""core.parallel; and a scan database registered several subjects at a time, bit for bit as one at a time."""
import json
import shutil
import threading

import numpy as np
import pytest

from hyojo.core.errors import HyojoError
from hyojo.core.scan.parallel import run_reporting
from hyojo.core.scan.registration import register_database


@pytest.fixture
def two_subject_db(scan_db_dir, tmp_path):
    """s000's neutral and "a", and a second subject made of the same files with "u" added, whose
    landmarks are missing (a failure in the middle of a parallel run)."""
    db = tmp_path / "db"
    shutil.copytree(scan_db_dir, db)
    shutil.copytree(db / "s000", db / "s001")
    (db / "s001" / "u.landmarks.json").unlink()
    manifest = json.loads((db / "manifest.json").read_text())
    first = manifest["subjects"][0]
    keep = {"s000": ("neutral", "a"), "s001": ("neutral", "a", "u")}
    manifest["subjects"] = [dict(first, id=name, files={e: "%s/%s.obj" % (name, e) for e in expressions})
                            for name, expressions in keep.items()]
    (db / "manifest.json").write_text(json.dumps(manifest))
    return db


def test_two_jobs_register_exactly_as_one(two_subject_db):
    db = two_subject_db
    caller = threading.get_ident()
    runs = {}
    for jobs in (1, 2):
        calls = []
        runs[jobs] = register_database(db, db / "template.obj", db / "template.landmarks.json", skip_failed=True,
                                       progress=lambda f, text: calls.append((f, text, threading.get_ident())),
                                       jobs=jobs)
        # One step per scan, in order, and always from the calling thread (Blender's progress bar).
        assert [round(f, 3) for f, _, _ in calls] == [0.2, 0.4, 0.6, 0.8, 1.0]
        assert {thread for _, _, thread in calls} == {caller}
        assert sum("failed" in text for _, text, _ in calls) == 1
    (db1, reports1, failures1), (db2, reports2, failures2) = runs[1], runs[2]
    assert list(failures1) == list(failures2) == [("s001", "u")] and "landmarks" in failures2[("s001", "u")]
    assert sorted(reports1) == sorted(reports2)
    assert np.array_equal(db1.neutrals, db2.neutrals) and np.array_equal(db1.expressions, db2.expressions)
    # The second subject is the first one's files: the same registration.
    assert np.array_equal(db2.neutrals[0], db2.neutrals[1])


def test_bad_job_count_is_refused(two_subject_db):
    db = two_subject_db
    with pytest.raises(HyojoError, match="jobs"):
        register_database(db, db / "template.obj", db / "template.landmarks.json", jobs=0)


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
