"""FeatherStar: locomotion and dispersal of the feather star *Promachocrinus kerguelensis*.

The package follows the data flow of the thesis model (Owsianowski, ch. 4-5):

``seawater`` -> ``morphology`` -> ``kinematics`` -> ``hydrodynamics`` -> ``performance``
-> ``dynamics`` -> ``energetics``, orchestrated by the chain ``locomotion`` (above the steps,
below ``report`` and ``cli``); ``environment`` and ``dispersal`` for the
Southern Ocean part. ``../shared/SPEC.md`` settles the thesis's ambiguities; every
switch it names is a keyword argument here.

The names a notebook needs are here, loaded on first use (``import featherstar`` imports
none of the science stack)::

    import featherstar as fs

    analysis = fs.LocomotionChain().run(fs.load_stroke("default"))
    env = fs.build_environment(fs.BuildConfig(resolution=100_000.0))
    run = fs.simulate(env, fs.Scenario.from_species(origins=["AS"]))
"""

from __future__ import annotations

from importlib import import_module as _import_module
from types import ModuleType as _ModuleType

TYPE_CHECKING = False  # typing costs more to import than this whole module
if TYPE_CHECKING:
    from typing import Any

__version__ = "0.1.0"

#: The package face: each public name and the sub-package that defines it.
_FACE = {
    # locomotion chain (thesis ch. 4.1-4.6)
    "AnalysisOptions": "locomotion",
    "LocomotionChain": "locomotion",
    "load_stroke": "locomotion",
    "load_species": "morphology",
    # environment chain (Sec 4.7)
    "BuildConfig": "environment",
    "build_environment": "environment",
    "environment_info": "environment",
    "open_environment": "environment",
    "Perturbation": "environment",
    "perturb_environment": "environment",
    "write_environment": "environment",
    # dispersal chain (Sec 4.8)
    "Scenario": "dispersal",
    "compare_environments": "dispersal",
    "comparison_table": "dispersal",
    "connectivity": "dispersal",
    "disperse": "dispersal",
    "load_scenarios": "dispersal",
    "run_ensemble": "dispersal",
    "simulate": "dispersal",
    "summarise": "dispersal",
}

__all__ = [
    "AnalysisOptions",
    "BuildConfig",
    "LocomotionChain",
    "Perturbation",
    "Scenario",
    "build_environment",
    "compare_environments",
    "comparison_table",
    "connectivity",
    "disperse",
    "environment_info",
    "load_scenarios",
    "load_species",
    "load_stroke",
    "open_environment",
    "perturb_environment",
    "run_ensemble",
    "simulate",
    "summarise",
    "write_environment",
]


def __getattr__(name: str) -> Any:
    """Import a face name from its sub-package on first access (PEP 562)."""
    package = _FACE.get(name)
    if package is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(_import_module(f"{__name__}.{package}"), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    """The face, ``__version__`` and the sub-packages already imported (tab completion)."""
    loaded = {k for k, v in globals().items() if isinstance(v, _ModuleType)
              and v.__name__.startswith(f"{__name__}.")}
    return sorted({*__all__, "__version__", *loaded})
