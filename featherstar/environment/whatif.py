"""What-if environments: an ENV.nc rebuilt with its ice edge moved, chlorophyll scaled, ….

A :class:`.perturbation.Perturbation` says what changes — the sea-ice edge moved north or
south by degrees of latitude, the chlorophyll and the currents scaled, the parametric
Antarctic Slope and Coastal Current switched off — and :func:`perturb_environment` rebuilds
the environment from the build record of the original ENV.nc (its global ``build_config``,
written by :func:`.builder.build_config`) through the same chain
(:func:`.builder.build_environment` → :func:`.builder.assemble_environment`): the ice
season, the ice-algae and ocean NPP, the seabed energy and the habitat follow the perturbed
inputs. The bathymetry and the tides do not change under these perturbations and are taken
from the original file (the tides are the slowest part of a build). The result records every
perturbation (global ``perturbation``, ``perturbed_from`` and each affected variable's
``provenance``).

How each perturbation acts (docs/decisions.md, "What-if environments"):

* **ice edge** — the observed default ice: the packaged NSIDC edge latitudes of every month
  are shifted before the cover is computed (:func:`.observed.observed_monthly`,
  ``ice_edge_shift``; the polynya mask stays that of the observed edge), so the cover, the
  effective thickness, the chlorophyll mask (the satellite sees water where the cover is
  < ½) and the ice-algae NPP follow; the parametric ice: the winter and summer edges of
  :class:`.parametric.SeaIceClimatology` are shifted (the COADS-observed part of its blend
  stays). A real ice dataset has no edge to move (refused);
* **chlorophyll** — the monthly surface chlorophyll times the factor (before the NPP);
* **current speed** — the monthly surface currents (and the ice drift of the real currents'
  gaps) times the factor; the coastal boundary is linear, so the mean current is scaled too;
* **slope current off** — :class:`.slope_current.AntarcticSlopeCurrent` with both core
  speeds 0 (default currents only).
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .._typing import BoolArray, FloatArray, PathLike
from ..errors import InputError
from .perturbation import Perturbation

if TYPE_CHECKING:
    import xarray as xr

    from .config import BuildConfig
    from .sources import EnvironmentSources

__all__ = ["check_edge_over_ocean", "perturb_environment", "read_build_config"]

#: The tidal variables of ENV.nc reused by a perturbed build.
TIDAL_VARIABLES = ("tidal_speed", "tidal_axis", "tidal_flood", "tidal_ebb", "tidal_speed_std",
                   "tidal_axis_bearing", "tidal_excursion")
#: Variables (by prefix) each perturbation changes, for their provenance.
_AFFECTED = {
    "ice_edge_shift": ("ice_", "npp", "chl_", "seabed_energy", "habitable", "years_habitable"),
    "chlorophyll_factor": ("npp", "chl_tot", "seabed_energy", "habitable", "years_habitable"),
    "current_speed_factor": ("current_",),
    "slope_current": ("current_",),
}

# ---------------------------------------------------------------------------------------------
# The build record
# ---------------------------------------------------------------------------------------------
def read_build_config(env: xr.Dataset, source: PathLike | None = None) -> BuildConfig:
    """The :class:`.config.BuildConfig` an ENV.nc was built with (its global ``build_config``).

    The record is :meth:`.config.BuildConfig.to_dict` as JSON, written by
    :func:`.builder.build_environment`.

    Parameters
    ----------
    env : xarray.Dataset
        The environment.
    source : str or Path, optional
        Its file, for the messages.

    Returns
    -------
    BuildConfig

    Raises
    ------
    InputError
        A file without a build record (built before it was written, or not by
        ``featherstar env build``), or an unreadable one.
    """
    from .config import BuildConfig

    text = env.attrs.get("build_config")
    if text is None:
        raise InputError("has no build record (global attribute build_config)",
                         source=source, variable="build_config",
                         fix="rebuild it with `featherstar env build` (files built before the "
                             "record was written, and synthetic worlds, cannot be perturbed)")
    try:
        data = json.loads(str(text))
    except ValueError as exc:
        raise InputError(f"unreadable build record ({exc})", source=source,
                         variable="build_config",
                         fix="rebuild it with `featherstar env build`") from None
    return BuildConfig.from_dict(data, source=source)


# ---------------------------------------------------------------------------------------------
# Checks and the rebuild
# ---------------------------------------------------------------------------------------------
def check_edge_over_ocean(edge_lat: FloatArray, edge_lon: FloatArray, lat: FloatArray,
                          lon: FloatArray, ocean: BoolArray, shift: float,
                          source: PathLike | None = None) -> None:
    """Refuse a shift that moves the ice edge onto land at every longitude and month.

    Parameters
    ----------
    edge_lat : ndarray (month, n)
        Edge latitudes [degrees north] at the *n* longitudes *edge_lon* (NaN: no edge).
    edge_lon : ndarray (n,)
        Their longitudes, degrees east.
    lat, lon, ocean : ndarray (y, x)
        The cells' latitude, longitude and ocean mask.
    shift : float
        The shift, degrees (positive north).

    Raises
    ------
    InputError
        When no ocean cell would lie south of the shifted edge anywhere (no sea ice left).
    """
    edge_lon = np.asarray(edge_lon, float)
    n = edge_lon.size
    step = 360.0 / n
    cells = np.asarray(ocean, bool)
    k = (np.round(np.mod(np.asarray(lon, float)[cells] - edge_lon[0], 360.0) / step)
         .astype(int) % n)
    southmost = np.full(n, np.inf)
    np.minimum.at(southmost, k, np.asarray(lat, float)[cells])
    moved = np.asarray(edge_lat, float) + shift
    has = np.isfinite(southmost)[None] & np.isfinite(moved)
    if has.any() and not (has & (moved >= southmost[None])).any():
        raise InputError(f"ice-edge shift {shift:+g} deg moves the edge onto land everywhere",
                         source=source or "--ice-edge",
                         fix="choose a smaller southward shift (no ocean cell would keep ice)")


def _check_edge(env: xr.Dataset, sources: EnvironmentSources, config: BuildConfig,
                shift: float, source: PathLike | None) -> None:
    """The edges the build would move, checked against the ocean (:func:`check_edge_over_ocean`)."""
    lat, lon = np.asarray(env["lat"].values, float), np.asarray(env["lon"].values, float)
    ocean = np.asarray(env["ocean"].values, bool)
    if sources.is_parametric("ice"):
        edge_lon = np.arange(-180.0, 180.0)
        t = (np.arange(12) + 0.5)[:, None]
        edges = np.asarray(config.physics.sea_ice.edge_latitude(t, edge_lon[None]), float)
    else:
        from .observed import read_packed_ice_edge

        edge = read_packed_ice_edge(None)
        first, last = config.years
        sel = edge.sel(year=slice(first, last))
        edges = np.asarray(sel.values, float).reshape(-1, edge.sizes["lon"])
        edge_lon = np.asarray(edge["lon"].values, float)
    check_edge_over_ocean(edges, edge_lon, lat, lon, ocean, shift, source)


def _check_sources(p: Perturbation, sources: EnvironmentSources, source: PathLike | None) -> None:
    if p.ice_edge_shift and sources.is_real("ice"):
        raise InputError(f"the ice of this file is the real dataset {sources.ice}: it has no "
                         "edge to move", source=source, variable="--ice-edge",
                         fix="perturb an environment with the default or parametric ice")
    if not p.slope_current and sources.is_real("currents"):
        raise InputError(f"the currents of this file are the real dataset {sources.currents}: "
                         "they have no parametric slope current", source=source,
                         variable="--slope-current",
                         fix="use it with an environment with the default currents")


def _reused_tides(env: xr.Dataset) -> xr.Dataset:
    """The tidal fields of *env*, in the layout of :func:`.tides.tidal_fields`."""
    import xarray as xr

    out = xr.Dataset(coords={"y": env["y"].values, "x": env["x"].values})
    for name in TIDAL_VARIABLES:
        if name in env:
            attrs = {k: v for k, v in env[name].attrs.items() if k != "grid_mapping"}
            attrs["provenance"] = (attrs.get("provenance", "")
                                   + "; reused from the original ENV.nc")
            out[name] = (("y", "x"), np.asarray(env[name].values, float), attrs)
    out.attrs = {k: env.attrs[k] for k in ("tide_constituents", "tide_window",
                                           "tide_n_times") if k in env.attrs}
    return out


def _record(env: xr.Dataset, p: Perturbation, origin: str) -> xr.Dataset:
    """*env* with the perturbation in its global and variable provenance."""
    text = p.describe()
    env.attrs["perturbation"] = text
    env.attrs["perturbation_json"] = json.dumps(dataclasses.asdict(p), sort_keys=True)
    env.attrs["perturbed_from"] = origin
    for key in p.changes:
        prefixes = _AFFECTED[key]
        for name in env.data_vars:
            if isinstance(name, str) and name.startswith(prefixes):
                prov = env[name].attrs.get("provenance", "")
                if "what-if:" not in prov:
                    env[name].attrs["provenance"] = f"{prov}; what-if: {text}"
    return env


def perturb_environment(env: xr.Dataset, perturbation: Perturbation, *,
                        source: PathLike | None = None,
                        sources: Mapping[str, PathLike | None] | None = None,
                        workers: int | None = None) -> xr.Dataset:
    """A what-if environment: *env* rebuilt from its build record with *perturbation*.

    Parameters
    ----------
    env : xarray.Dataset
        An ENV.nc built by :func:`.builder.build_environment` (global ``build_config``).
    perturbation : Perturbation
        What changes.
    source : str or Path, optional
        The file *env* was read from (for messages and ``perturbed_from``).
    sources : dict, optional
        ``{"data_dir": …, "ferret_dir": …}`` where the inputs are now, when they moved.
    workers : int, optional
        Threads of the NPP chain.

    A file that is itself a what-if (global ``perturbation_json``) is rebuilt with both
    perturbations (:meth:`Perturbation.then`): the build record is the original's.

    Returns
    -------
    xarray.Dataset
        The perturbed ENV.nc: NPP, seabed energy, habitat and currents recomputed with the
        same functions; depth and tides taken from *env*; global ``perturbation``,
        ``perturbation_json``, ``perturbed_from`` and a ``what-if:`` note in the provenance
        of every variable that changed.

    Raises
    ------
    InputError
        A file without a build record; an ice shift with real ice or a slope current switched
        off with real currents; an edge moved onto land everywhere; missing input files.
    """
    from .builder import build_environment

    config = read_build_config(env, source)
    build_sources = config.sources
    prior = env.attrs.get("perturbation_json")
    if prior is not None:  # a what-if of a what-if: both, from the original's build record
        try:
            earlier = Perturbation(**json.loads(str(prior)))
        except (ValueError, TypeError):
            raise InputError("unreadable perturbation record", source=source,
                             variable="perturbation_json",
                             fix="perturb the original environment instead") from None
        perturbation = earlier.then(perturbation)
    # the fields differ in type (choice str, directory); __post_init__ checks each one
    moved: dict[str, Any] = {k: v for k, v in (sources or {}).items() if v is not None}
    if moved:
        build_sources = dataclasses.replace(build_sources, **moved)
    config = dataclasses.replace(config, sources=build_sources)
    if workers is not None:
        config = dataclasses.replace(config, workers=workers)
    _check_sources(perturbation, build_sources, source)
    if perturbation.ice_edge_shift:
        _check_edge(env, build_sources, config, perturbation.ice_edge_shift, source)
    import xarray as xr

    depth = xr.DataArray(np.asarray(env["depth"].values, float), dims=("y", "x"),
                         coords={"y": env["y"].values, "x": env["x"].values},
                         attrs={k: v for k, v in env["depth"].attrs.items()
                                if k != "grid_mapping"})
    out = build_environment(config, perturbation=perturbation, depth=depth,
                            tides=_reused_tides(env))
    return _record(out, perturbation, str(source) if source is not None else "")
