"""Small analytic worlds for the dispersal tests (built with ``synthetic_environment``)."""

import numpy as np
import pytest

from featherstar.environment.synthetic import synthetic_environment

#: 41 x 41 cells of 25 km: the centre cell (20, 20) sits on the South Pole.
RES = 25_000.0
HALF = 512_500.0
CENTRE = (20, 20)


def world(current=(0.0, 0.0), tidal_speed=0.0, **kw):
    """A 41 x 41 world centred on the pole (every cell habitable by default)."""
    return synthetic_environment(resolution=RES, half_width=HALF, current=current,
                                 tidal_speed=tidal_speed, **kw)


def random_world(rng, current=0.1, tide=0.3):
    """A 41 x 41 world with random currents (scale *current*, m s-1) and random tides
    (|amplitude| of scale *tide*, m s-1; axes uniform in [0, π))."""
    env = world()
    shape = env["current_x"].shape
    for name, scale in (("current_x", current), ("current_y", current), ("tidal_speed", tide)):
        env[name] = env[name].copy(data=scale * rng.standard_normal(shape))
    env["tidal_speed"] = np.abs(env["tidal_speed"])
    env["tidal_axis"] = env["tidal_axis"].copy(data=rng.uniform(0, np.pi, shape))
    return env


def set_energy(env, energy):
    """Replace every seabed-energy map of *env* by *energy* (cal m-2 d-1, (y, x))."""
    env = env.copy()
    for name in ("seabed_energy", "seabed_energy_max", "seabed_energy_mean",
                 "seabed_energy_min"):
        env[name] = env[name].copy(data=np.asarray(energy, dtype=float))
    return env


@pytest.fixture
def still_world():
    return world()


@pytest.fixture
def pole():
    """The (lat, lon) of the centre cell."""
    return (-90.0, 0.0)
