"""Shared benchmark worlds."""

import numpy as np
import pytest

from featherstar.environment.grid import DEFAULT_HALF_WIDTH, DEFAULT_RESOLUTION
from featherstar.environment.synthetic import synthetic_environment


def make_ring_world(resolution=DEFAULT_RESOLUTION):
    """A habitable annulus 1.2-1.6 Mm from the pole (a "shelf") in an uninhabitable ocean,
    with a 0.03 m s-1 circumpolar current along it and 0.05 m s-1 tides."""
    env = synthetic_environment(resolution, DEFAULT_HALF_WIDTH, tidal_speed=0.05)
    x, y = np.meshgrid(env["x"].values, env["y"].values)
    r = np.hypot(x, y)
    energy = np.where((r > 1.2e6) & (r < 1.6e6), 178.8, 20.0)
    for name in ("seabed_energy", "seabed_energy_max", "seabed_energy_mean",
                 "seabed_energy_min"):
        env[name] = env[name].copy(data=energy)
    speed = 0.03 * np.exp(-(((r - 1.4e6) / 3e5) ** 2))
    env["current_x"] = env["current_x"].copy(data=-speed * y / np.maximum(r, 1.0))
    env["current_y"] = env["current_y"].copy(data=speed * x / np.maximum(r, 1.0))
    return env


@pytest.fixture(scope="session")
def ring_world():
    """Factory of the ring world at a given resolution [m]."""
    return make_ring_world
