"""The built-in sample database (no ../shared needed), shared by the model stage's tests."""
import pytest


@pytest.fixture(scope="session")
def sample_db_dir(tmp_path_factory):
    """6 procedural subjects x 8 expressions (core/sample)."""
    from hyojo.core.sample.sample_faces import write_sample_database
    out = tmp_path_factory.mktemp("sample_db") / "db"
    write_sample_database(str(out), subjects=6)
    return str(out)


@pytest.fixture(scope="session")
def sample_db(sample_db_dir):
    from hyojo.core.model.database import load_database
    return load_database(sample_db_dir)
