"""Fixtures for the tracking tests: a synthetic crinoid filmed by a pinhole camera."""

import numpy as np
import pytest

from featherstar.tracking.camera import Camera
from featherstar.tracking.synthetic import make_footage

PITCH, ROLL, HEADING = -44.0, 2.0, 12.0


@pytest.fixture(scope="session")
def camera():
    return Camera(pitch_deg=PITCH, roll_deg=ROLL)


@pytest.fixture(scope="session")
def footage(camera):
    return make_footage(camera, arms=("A", "B"), heading_deg=HEADING, n_frames=30)


def config_text(chi, *, method="exact", regression="none", extra=""):
    return f"""
fps = 15
[camera]
resolution = [1280, 720]
fov_deg = [45.0, 29.0]
pitch_deg = {PITCH}
roll_deg = {ROLL}
[laser]
reference_frame = 0
[rectification]
method = "{method}"
[organism]
orientation_deg = {chi}
[scale]
regression = "{regression}"
{extra}
"""


@pytest.fixture
def rng():
    return np.random.default_rng(1)
