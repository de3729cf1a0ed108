"""Shared pytest fixtures."""

import atexit
import os
import shutil
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

# the footprint cache of the whole session (subprocesses inherit it): never the user's own
os.environ["FEATHERSTAR_CACHE_DIR"] = tempfile.mkdtemp(prefix="featherstar-test-cache-")
atexit.register(shutil.rmtree, os.environ["FEATHERSTAR_CACHE_DIR"], True)
#: Real data for tests, laid next to the repository (never copied into it).
SHARED_DATA = REPO.parent / "shared" / "data"


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """Folder of real test files (``../shared/data``); skips when it is not laid out."""
    if not SHARED_DATA.is_dir():
        pytest.skip("../shared/data is not available")
    return SHARED_DATA
