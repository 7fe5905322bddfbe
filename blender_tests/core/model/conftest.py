"""A small sample database from the face pack (no ../shared needed), shared by the model stage's tests."""
import pytest

from conftest import make_face_db


@pytest.fixture(scope="session")
def sample_db_dir(tmp_path_factory):
    """6 people x 8 expressions drawn from the face pack (core/sample), seed 3."""
    return make_face_db(tmp_path_factory.mktemp("sample_db") / "db", 6, seed=3)


@pytest.fixture(scope="session")
def sample_db(sample_db_dir):
    from hyojo.core.model.database import load_database
    return load_database(sample_db_dir)
