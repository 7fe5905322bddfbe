"""Registration's memory grows at most linearly with the scan's points, and a 1-million-point scan
stays within 2 GiB by that line (make bench-scan-memory measures 1.15 million points directly):
bench/bench_scan_memory.py registers the sample scan and its subdivision in fresh processes."""
import json
import os
import subprocess
import sys

import pytest

from conftest import REPO

if "bpy" in sys.modules:
    pytest.skip("measures fresh /usr/bin/python3 processes; run from plain Python", allow_module_level=True)
if os.environ.get("HYOJO_SANITIZED"):
    pytest.skip("AddressSanitizer's shadow memory is not the registration's", allow_module_level=True)

GIB = 1024 ** 3


def test_memory_grows_at_most_linearly_and_a_million_points_fit_in_2_gib(scan_db_dir):
    out = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "bench", "bench_scan_memory.py"), "--db",
                          scan_db_dir, "--subdivisions", "0", "1", "--json"],
                         check=True, capture_output=True, text=True, timeout=600).stdout
    small, large = json.loads(out.strip().splitlines()[-1])
    growth = [r["peak"] - r["before"] for r in (small, large)]
    assert large["points"] > 3.5 * small["points"] and growth[0] > 0
    # No worse than linear in the points (the template's share does not grow).
    assert growth[1] / growth[0] <= large["points"] / small["points"], (small, large)
    per_point = (growth[1] - growth[0]) / (large["points"] - small["points"])
    million = large["peak"] + per_point * (10 ** 6 - large["points"])
    assert million < 2 * GIB, "%.2f GiB for a million points by the measured line" % (million / GIB)
