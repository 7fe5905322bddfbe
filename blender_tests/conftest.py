"""Shared fixtures: the add-on package on sys.path, and face databases made from ../shared's corpus."""
import os
import subprocess
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(REPO), "shared")
MAKE_FACE_DB = os.path.join(SHARED, "tools", "make_face_db.py")
sys.path.insert(0, os.path.join(REPO, "addon"))


def make_face_db(out, subjects, *extra):
    if not os.path.exists(MAKE_FACE_DB):
        pytest.skip("needs ../shared/tools/make_face_db.py and the ICT corpus")
    subprocess.run(["/usr/bin/python3", MAKE_FACE_DB, "--out", str(out), "--subjects", str(subjects), *extra],
                   check=True, capture_output=True)
    return str(out)


@pytest.fixture(scope="session")
def mesh_db_dir(tmp_path_factory):
    """12 subjects x 8 expressions in the ICT topology (13,294 vertices), seed 0."""
    return make_face_db(tmp_path_factory.mktemp("db_mesh") / "db", 12)


@pytest.fixture(scope="session")
def mesh_db(mesh_db_dir):
    from hyojo.core.model.database import load_database
    return load_database(mesh_db_dir)


@pytest.fixture(scope="session")
def scan_db_dir(tmp_path_factory):
    """One subject's 8 simulated range scans (own topology, pose jitter, noise) with ground truth."""
    return make_face_db(tmp_path_factory.mktemp("db_scan") / "db", 1, "--kind", "scan")
