"""Shared fixtures: the add-on package on sys.path, and face databases drawn from the built-in face
pack (bin/hyojo sample-db), so every test runs without ../shared. ICT-FaceKit's full corpus in
../shared is used only by the tests that check the pack against it or need all 100 modes."""
import os
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(REPO), "shared")
ICT_CORPUS = os.path.join(SHARED, "corpus")
sys.path.insert(0, os.path.join(REPO, "addon"))


def make_face_db(out, subjects, kind="mesh", **options):
    """A sample database from the face pack (seed 0 unless told): `subjects` people x 8 expressions."""
    from hyojo.core.sample.sample_database import write_sample_database
    return write_sample_database(str(out), subjects, options.pop("seed", 0), kind=kind, **options)


def needs_ict_corpus():
    """Skips the calling test when ../shared's ICT-FaceKit corpus (all 100 identity modes) is absent."""
    if not os.path.exists(os.path.join(ICT_CORPUS, "ict_face_model.npz")):
        pytest.skip("needs ../shared/corpus (ICT-FaceKit's full model: all 100 identity modes, not only the pack's 60)")
    return ICT_CORPUS


@pytest.fixture(scope="session")
def mesh_db_dir(tmp_path_factory):
    """12 people x 8 expressions in the pack's skin topology (13,294 vertices), seed 0."""
    return make_face_db(tmp_path_factory.mktemp("db_mesh") / "db", 12)


@pytest.fixture(scope="session")
def mesh_db(mesh_db_dir):
    from hyojo.core.model.database import load_database
    return load_database(mesh_db_dir)


@pytest.fixture(scope="session")
def scan_db_dir(tmp_path_factory):
    """One person's 8 simulated range scans (own topology, pose jitter, noise) with ground truth."""
    return make_face_db(tmp_path_factory.mktemp("db_scan") / "db", 1, kind="scan")


@pytest.fixture(scope="session")
def face_pack_path():
    """The built-in face pack (identity modes and 53 expression blendshapes), as a path."""
    from hyojo.core.face_pack import load_face_pack
    return load_face_pack().path
