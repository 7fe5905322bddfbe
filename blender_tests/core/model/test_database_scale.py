"""make bench-scale's measurement on small sizes: bench/bench_scale.py builds a database and its
first subjects in fresh processes, reports time and peak memory that grow with the subjects, and
draws its plot as an SVG (no plotting library)."""
import json
import os
import subprocess
import sys
import xml.dom.minidom

import pytest

from conftest import REPO

if "bpy" in sys.modules:
    pytest.skip("measures fresh /usr/bin/python3 processes; run from plain Python", allow_module_level=True)
if os.environ.get("HYOJO_SANITIZED"):
    pytest.skip("AddressSanitizer's shadow memory is not the model's", allow_module_level=True)


def test_growth_is_measured_per_size_and_plotted(mesh_db_dir, tmp_path):
    plot = tmp_path / "scale.svg"
    out = subprocess.run(["/usr/bin/python3", os.path.join(REPO, "bench", "bench_scale.py"), "--database",
                          str(mesh_db_dir), "--sizes", "3,12", "--plot", str(plot), "--json"],
                         check=True, capture_output=True, text=True, timeout=300).stdout
    small, large = json.loads(out.strip().splitlines()[-1])
    assert (small["subjects"], small["meshes"]) == (3, 24) and (large["subjects"], large["meshes"]) == (12, 96)
    for row in (small, large):
        assert row["load_s"] > 0 and row["build_s"] > 0 and row["cpu_s"] > 0 and row["components"] >= 1
    # The larger database holds four times the meshes: more memory, all of it within 1 GiB here.
    assert small["peak_gib"] < large["peak_gib"] < 1.0, (small, large)
    assert "| 12 | 96 |" in out
    svg = xml.dom.minidom.parse(str(plot))
    lines = svg.getElementsByTagName("polyline")
    assert len(lines) == 2 and all(len(l.getAttribute("points").split()) == 2 for l in lines)
