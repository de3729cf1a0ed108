"""The environment build: readers → light → NPP → food → currents → tides → ENV.nc.

One chain for every build (thesis Sec 4.7 chain, results Sec 5.7): :func:`build_environment`
takes each field — bathymetry, chlorophyll, clouds, ice, currents, tides — from the source
:class:`.sources.EnvironmentSources` names for it (the offline default of
:mod:`.default_fields` or the thesis dataset of :mod:`.real_fields`) and hands them to
:func:`assemble_environment`, the one place the coastal treatment and every derived field are
decided: clear-sky PAR, clouds, ocean and ice chlorophyll and NPP
(:func:`.production.monthly_npp`, Eq 4.85–4.92), Suess flux and seabed energy (Eq 4.93),
annual means, habitability and the max / mean / min year maps
(:func:`.food.productivity_statistics`, Figs 5.28–5.31), mean currents with no flow into the
coast (Fig 5.32) and tides (:func:`.tides.tidal_fields`, Eq 4.96–4.97, Figs 5.33–5.34),
assembled into the ENV.nc contract (:mod:`.contract`).

:func:`demo_environment` (every field default, ``featherstar env build --source demo``) and
:func:`real_environment` (every field real, ``--source real``) are the two presets.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from .. import __version__
from .._typing import BoolArray, PathLike
from .config import BuildConfig
from .defaults import FieldPhysics
from .sources import EnvironmentSources

if TYPE_CHECKING:
    import pandas as pd

    from .perturbation import Perturbation

__all__ = ["assemble_environment", "build_environment", "demo_environment",
           "real_environment"]

#: What each offline source of a field is made of, and whether it is observed or parametric
#: (global attributes ``default_inputs`` and ``provenance_<field>``).
OFFLINE_INPUTS = {
    ("bathymetry", "default"): "observed: ETOPO5 5-minute elevation (NGDC 1988; ferret-datasets)",
    ("chlorophyll", "default"): "observed: NASA NEO MODIS-Aqua monthly chlorophyll-a "
                                "MY1DMM_CHLORA 2015-01 ... 2016-07 (packaged), one year "
                                "repeated, masked by the ice of each year",
    ("chlorophyll", "parametric"): "parametric: featherstar.environment.parametric "
                                   "ChlorophyllClimatology (synthetic)",
    ("clouds", "default"): "observed climatology: Esbensen & Kushnir (1981) monthly "
                           "cloudiness (ferret-datasets)",
    ("ice", "default"): "observed: NSIDC-0051 15 % sea-ice edge of each year (packaged, "
                        "sospatial) + ASPeCt thickness by region and season (Worby et al. "
                        "2008, packaged)",
    ("ice", "parametric"): "parametric: COADS freezing SST (ferret-datasets) + "
                           "featherstar.environment.parametric SeaIceClimatology (synthetic)",
    ("currents", "default"): "observed climatologies + parametric: Levitus (1982) geostrophy, "
                             "FNOC-wind Ekman drift (ferret-datasets) + the parametric "
                             "Antarctic Slope / Coastal Current (synthetic)",
    ("tides", "default"): "parametric: featherstar.environment.parametric TidalClimatology "
                          "(synthetic)",
}
_YEARS_NOTE = ("years: the observed sea ice of each year (NSIDC-0051); the chlorophyll is "
               "the one observed year repeated; parametric fields (if any) are synthetic "
               "years modulated by the Antarctic Circumpolar Wave")


def build_environment(config: BuildConfig | None = None, *,
                      perturbation: Perturbation | None = None,
                      depth: xr.DataArray | None = None,
                      tides: xr.Dataset | None = None) -> xr.Dataset:
    """ENV.nc of the build *config* describes, each field from the source it names.

    Parameters
    ----------
    config : BuildConfig, optional
        Grid, years, the source of each field and the data folders, the optional bottom
        layer, the physics of the default fields, the habitability and the execution
        (default: every field default, the demo; :meth:`BuildConfig.resolve` merges a
        preset, a TOML file and explicit arguments).
    perturbation : Perturbation, optional
        A what-if (:mod:`.perturbation`): the ice edge moved, the chlorophyll and currents
        scaled, the slope current off (default: none).
    depth : xarray.DataArray (y, x), optional
        The depth of an earlier build on the same grid, reused instead of the bathymetry.
    tides : xarray.Dataset, optional
        The tidal fields of an earlier build on the same grid (:func:`.tides.tidal_fields`
        layout), reused instead of recomputing them.

    Returns
    -------
    xarray.Dataset
        ENV.nc (:func:`assemble_environment`); global ``source`` (``demo``, ``real`` or
        ``mixed``), ``field_sources`` and ``build_config`` (the JSON build record a what-if
        rebuilds from: :meth:`BuildConfig.to_dict`); each variable's ``provenance`` names
        its inputs (the parametric ones carry ``synthetic``). With
        ``config.bottom_currents``, also ``bottom_current_x/y``
        (:func:`.bottom_currents.add_bottom_currents`, averaged over the build's years).

    Raises
    ------
    InputError
        Before any work: a build that would not fit in memory
        (:meth:`BuildConfig.check_memory`), every missing real file of the fields asked for,
        with how to get each dataset, and every missing ferret file with the apt command.
    """
    from .default_fields import demo_inputs, monthly_time
    from .grid import polar_stereographic_grid
    from .real_fields import real_bathymetry

    config = config or BuildConfig()
    if not isinstance(config, BuildConfig):
        from ..errors import InputError

        raise InputError(f"expected a BuildConfig, got {type(config).__name__}",
                         variable="config", fix="pass BuildConfig(...) or "
                         "BuildConfig.resolve(source, config_file, **settings)")
    config.check_memory()
    record = config  # the build record keeps the config before any perturbation
    if perturbation is not None:
        config = perturbation.apply(config)
    sources, physics = config.sources, config.physics
    first, last = config.years
    default = sources.default_fields
    files, data_dir = _input_files(sources, (first, last))
    bottom_files = None
    if config.bottom_currents is not None:  # checked before any work
        from .bottom_currents import glorys_files

        bottom_files = glorys_files(sources.data_dir)

    grid = polar_stereographic_grid(config.resolution, config.half_width)
    time = monthly_time(first, last)
    if depth is None and sources.is_real("bathymetry"):
        depth = real_bathymetry(files, grid)
    inputs = None
    if default:
        fields = [f for f in default if f != "bathymetry" or depth is None]
        inputs = demo_inputs(config, sources.ferret_dir, fields=fields, depth=depth,
                             parametric=sources.parametric_fields)
        if depth is None:
            depth = inputs["depth"]
    assert depth is not None  # the bathymetry is real (read above) or default (in the inputs)
    shift = 0.0 if perturbation is None else perturbation.ice_edge_shift
    chl, cloud, thickness, cover = _monthly_fields(config, files, inputs, grid, time, depth,
                                                   ice_edge_shift=shift)
    currents, ice_drift = _surface_currents(sources, files, inputs, physics, grid)
    if perturbation is not None:
        chl, currents, ice_drift = _scaled(perturbation, chl, currents, ice_drift)
    if tides is None:
        tides = _tides(config, files, inputs, grid, depth)

    attrs = _build_attrs(sources, (first, last), data_dir)
    attrs["build_config"] = json.dumps(record.to_dict(), sort_keys=True)
    env = assemble_environment(
        grid, depth, chl, cloud, thickness, currents, tides, ice_drift=ice_drift,
        ice_cover=cover, feeding_radius=config.feeding_radius, cost_of_living=config.cost_of_living,
        suess_cap=physics.suess_cap, workers=config.workers,
        coastal_boundary=physics.coastal_boundary, coastal_width=physics.coastal_width,
        attrs=attrs)
    if not sources.is_real("currents"):
        assert inputs is not None  # the default currents are a default field
        env["geostrophic_valid"] = inputs["geostrophic_valid"] & env["ocean"]
        env["geostrophic_valid"].attrs = dict(inputs["geostrophic_valid"].attrs,
                                              grid_mapping="spatial_ref")
    if bottom_files is not None and config.bottom_currents is not None:  # set together
        from .bottom_currents import add_bottom_currents

        env = add_bottom_currents(env, config.bottom_currents, files=bottom_files,
                                  years=(first, last),
                                  coastal_boundary=physics.coastal_boundary,
                                  coastal_width=physics.coastal_width)
    return env


def _scaled(perturbation: Perturbation, chl: xr.DataArray, currents: xr.Dataset,
            ice_drift: xr.Dataset | None
            ) -> tuple[xr.DataArray, xr.Dataset, xr.Dataset | None]:
    """The chlorophyll and the currents (and ice drift) times the factors of *perturbation*."""
    f_chl, f_cur = perturbation.chlorophyll_factor, perturbation.current_speed_factor
    if f_chl != 1.0:
        chl = (chl * f_chl).assign_attrs(chl.attrs)
    if f_cur != 1.0:
        def scale(ds: xr.Dataset) -> xr.Dataset:
            out = ds.copy()
            for name in ds.data_vars:
                out[name] = (ds[name] * f_cur).assign_attrs(ds[name].attrs)
            return out

        currents = scale(currents)
        ice_drift = None if ice_drift is None else scale(ice_drift)
    return chl, currents, ice_drift


def _input_files(sources: EnvironmentSources,
                 years: tuple[int, int]) -> tuple[dict, PathLike | None]:
    """The files of the real fields and the data directory, after checking every input.

    Raises one :class:`InputError` for the missing real files of the fields asked for, then
    one for the missing ferret files of the default ones, before any work is done.
    """
    from .default_fields import offline_files
    from .readers.ferret import ferret_paths
    from .real_fields import real_input_files

    real, default = sources.real_fields, sources.default_fields
    data_dir = sources.data_dir
    files: dict = {}
    if real:
        if data_dir is None:
            from .catalog import default_data_dir

            data_dir = default_data_dir()
        bathy = sources.bathymetry if sources.bathymetry in ("ibcso", "gebco") else None
        files = real_input_files(data_dir, years, real, bathymetry=bathy)
    if default:
        ferret_paths(sources.ferret_dir, offline_files(default, sources.parametric_fields))
    return files, data_dir


def _monthly_fields(config: BuildConfig, files: dict, inputs: xr.Dataset | None,
                    grid: xr.Dataset, time: pd.DatetimeIndex, depth: xr.DataArray, *,
                    ice_edge_shift: float = 0.0
                    ) -> tuple[xr.DataArray, xr.DataArray, xr.DataArray, xr.DataArray | None]:
    """Monthly chlorophyll, cloud fraction, ice thickness and ice cover, each from its source.

    The default chlorophyll and ice are the packaged observations (:mod:`.observed`), the
    parametric ones those of :func:`.default_fields.default_monthly`. The ice cover exists
    with the default and the parametric ice (None with a real one). *ice_edge_shift* moves
    the observed ice edge (degrees latitude, positive north; :func:`.observed.observed_monthly`).
    """
    from .default_fields import default_monthly
    from .observed import observed_monthly
    from .real_fields import real_ice_thickness, real_monthly

    sources = config.sources
    chl = cloud = thickness = cover = None
    if inputs is not None:
        p_chl, cloud, p_thick, p_cover = default_monthly(inputs, config)
        if sources.is_parametric("ice"):
            thickness, cover = p_thick, p_cover
        if sources.is_parametric("chlorophyll"):
            chl = p_chl
    observed = [f for f in ("chlorophyll", "ice") if getattr(sources, f) == "default"]
    if observed:
        ocean = depth.notnull() & (depth > 0)
        obs = observed_monthly(grid, ocean, time, chunk_x=config.chunk_x,
                               ice="ice" in observed, chlorophyll="chlorophyll" in observed,
                               ice_cover=cover, ice_edge_shift=ice_edge_shift)
        if "ice" in observed:
            thickness, cover = obs["ice_thickness"], obs["ice_cover"]
        if "chlorophyll" in observed:
            chl = obs["chl_sat"]
    if sources.is_real("chlorophyll"):
        chl = real_monthly(files["chlorophyll"], "chlorophyll", grid, time)
    if sources.is_real("clouds"):
        cloud = real_monthly(files["cloud"], "cloud_fraction", grid, time)
    if sources.is_real("ice"):
        thickness, cover = real_ice_thickness(files, grid, time), None
    # every source (default, parametric, real) gives these three
    assert chl is not None and cloud is not None and thickness is not None
    return chl, cloud, thickness, cover


def _surface_currents(sources: EnvironmentSources, files: dict, inputs: xr.Dataset | None,
                      physics: FieldPhysics, grid: xr.Dataset
                      ) -> tuple[xr.Dataset, xr.Dataset | None]:
    """Monthly surface currents and, with the real currents, the ice drift of their gaps."""
    from .default_fields import default_currents
    from .real_fields import real_currents

    if sources.is_real("currents"):
        return real_currents(files, grid)
    assert inputs is not None  # the default currents are a default field
    return default_currents(inputs, physics.slope_current, physics.shelf_currents,
                            physics.pop_file), None


def _tides(config: BuildConfig, files: dict, inputs: xr.Dataset | None, grid: xr.Dataset,
           depth: xr.DataArray) -> xr.Dataset:
    """Tidal fields over the prediction window of *config*, real or parametric."""
    from .default_fields import default_tide_transports
    from .real_fields import real_tides
    from .tides import prediction_times, tidal_fields

    physics = config.physics
    times = prediction_times(physics.tide_start, physics.tide_days, physics.tide_step_hours)
    if config.sources.is_real("tides"):
        return real_tides(files, grid, depth, workers=config.workers, times=times,
                          min_depth=physics.tide_min_depth)
    assert inputs is not None  # the default tides are a default field
    tu, tv, _ = default_tide_transports(inputs, physics)
    return tidal_fields(tu, tv, depth, times=times, convergence=inputs,
                        workers=config.workers, min_depth=physics.tide_min_depth)


def _build_attrs(sources: EnvironmentSources, years: tuple[int, int],
                 data_dir: PathLike | None) -> dict[str, str | int]:
    """Global attributes of a build: its sources, years and the provenance of every field.

    ``provenance_<field>`` says for each field whether it is observed (which product, which
    years) or parametric (:data:`OFFLINE_INPUTS`; the real datasets are observed).
    """
    first, last = years
    real, default = sources.real_fields, sources.default_fields
    kind = sources.kind
    attrs: dict[str, str | int] = {"source": kind, "synthetic": 0,
                                   "field_sources": sources.describe(),
                                   "years": f"{first}-{last}"}
    if default:
        attrs["default_inputs"] = "; ".join(
            f"{f}: {OFFLINE_INPUTS[(f, getattr(sources, f))]}" for f in default)
        attrs["years_note"] = _YEARS_NOTE
    for f in default:
        attrs[f"provenance_{f}"] = OFFLINE_INPUTS[(f, getattr(sources, f))]
    for f in real:
        attrs[f"provenance_{f}"] = f"observed: {getattr(sources, f)} dataset, years " \
            f"{first}-{last} ({data_dir})"
    if real:
        attrs["data_dir"] = str(data_dir)
    return attrs


def demo_environment(config: BuildConfig | None = None,
                     folder: PathLike | None = None) -> xr.Dataset:
    """The default environment (:mod:`.observed`, :mod:`.default_fields`; docs/decisions.md).

    Parameters
    ----------
    config : BuildConfig, optional
        Resolution, years and the parameters of the climatologies; its sources are replaced
        by every field default.
    folder : str or Path, optional
        Folder of the ferret-datasets files; default :data:`.readers.ferret.FERRET_DATA`.

    Returns
    -------
    xarray.Dataset
        ENV.nc, ``source = "demo"``: observed chlorophyll and sea ice (the packaged MODIS
        months, NSIDC ice edge, ASPeCt thickness), ferret-datasets climatologies; the
        parametric fields (tides, the slope current) carry ``synthetic`` in their provenance.

    Raises
    ------
    InputError
        When a ferret file is missing (naming it and the apt command) or unreadable.
    """
    config = config or BuildConfig()
    return build_environment(dataclasses.replace(
        config, sources=EnvironmentSources(ferret_dir=None if folder is None else Path(folder)),
        bottom_currents=None))


def real_environment(data_dir: PathLike, years: str | tuple[int, int] = (2003, 2018),
                     resolution: float | None = None,
                     half_width: float | None = None, *, feeding_radius: float | None = None,
                     cost_of_living: float | None = None, suess_cap: bool = True,
                     workers: int | None = None) -> xr.Dataset:
    """ENV.nc from the thesis's real datasets (Sec 4.7) with the readers of :mod:`.readers`.

    Bathymetry (IBCSO, cubic), NEO chlorophyll and cloud fraction (bilinear), GIOMAS ice
    thickness (curvilinear interpolation), OSCAR currents with NSIDC ice drift in the gaps
    (monthly means), CATS2008 tides through pyTMD (transport ÷ max(depth, 10 m)), BedMachine
    ice shelves (optional; their cells are not ocean). The mean current gets the same coastal
    boundary as the default build (:func:`assemble_environment`); OSCAR is already the 0–30 m
    mean and, with the ice drift in its gaps, an observed field, so no Ekman or parametric
    slope-current overlay is added. See :mod:`.real_fields` for the layout.

    Raises
    ------
    InputError
        Naming every missing file and how to get it (before any work is done).
    """
    config = BuildConfig.resolve("real", data_dir=data_dir, years=years, resolution=resolution,
                                 half_width=half_width, feeding_radius=feeding_radius,
                                 cost_of_living=cost_of_living, suess_cap=suess_cap,
                                 workers=workers)
    return build_environment(config)


# ---------------------------------------------------------------------------------------------
# The chain and the ENV.nc contract
# ---------------------------------------------------------------------------------------------
def _compute(objs: Sequence[xr.DataArray], workers: int | None) -> tuple[xr.DataArray, ...]:
    import dask

    with dask.config.set(scheduler="threads", num_workers=workers or os.cpu_count() or 1):
        return dask.compute(*objs)


def assemble_environment(grid: xr.Dataset, depth: xr.DataArray, chl_sat: xr.DataArray,
                         cloud_fraction: xr.DataArray, ice_thickness: xr.DataArray,
                         currents: xr.Dataset, tides: xr.Dataset, *,
                         ice_drift: xr.Dataset | None = None,
                         ice_cover: xr.DataArray | None = None,
                         feeding_radius: float | None = None,
                         cost_of_living: float | None = None,
                         suess_cap: bool = True, min_months: int = 12,
                         workers: int | None = None,
                         coastal_boundary: bool = True, coastal_width: float = 25e3,
                         attrs: dict | None = None) -> xr.Dataset:
    """Run light → NPP → seabed energy → statistics → currents and assemble ENV.nc.

    Parameters
    ----------
    grid : xarray.Dataset
        Model grid (:func:`.grid.polar_stereographic_grid`).
    depth : xarray.DataArray (y, x)
        Depth, m positive down, NaN on land.
    chl_sat, cloud_fraction, ice_thickness : xarray.DataArray (time, y, x)
        Monthly surface chlorophyll (mg m-3, NaN where not seen), cloud fraction (0–1) and
        effective ice thickness (m) — NumPy- or dask-backed.
    currents : xarray.Dataset
        Monthly east/north surface currents ``u_east``, ``v_north`` (time, y, x), m s-1.
    tides : xarray.Dataset
        Output of :func:`.tides.tidal_fields` (``tidal_speed``, ``tidal_axis`` …).
    ice_drift : xarray.Dataset, optional
        Monthly sea-ice drift to fill the current gaps.
    ice_cover : xarray.DataArray (time, y, x), optional
        Ice cover 0–1 (for the ``ice_cover_mean`` map only).
    feeding_radius, cost_of_living : float
        Habitability (m, cal d-1).
    suess_cap : bool
        Cap the Suess ratio at 1.
    min_months : int
        Minimum valid months for the mean current of a cell.
    workers : int, optional
        Threads for dask.
    coastal_boundary : bool
        Remove the onshore component of the mean current next to the coast
        (:func:`.currents.with_coastal_boundary`: fully within 1.5 cells, then decaying with
        ``coastal_width``) — the one place both builds get their coastal treatment.
    coastal_width : float
        e-folding distance of that condition beyond the first 1.5 cells [m].
    attrs : dict, optional
        Global attributes.

    Returns
    -------
    xarray.Dataset
        The ENV.nc contract (:data:`.contract.ENV_REQUIRED_VARIABLES`) plus the maps of
        Figs 5.20–5.34: ``ice_thickness_mean``/``_std``, ``ice_cover_mean``, ``chl_tot_mean``,
        ``chl_ice_mean``, ``cloud_fraction_mean``, ``par_mean``, ``npp_ocean``, ``npp_ice``,
        ``npp_std``, ``seabed_energy_std``, ``seabed_energy_annual`` (year, y, x),
        ``habitable_share`` and ``habitable_share_south_of_60`` (year), ``years_habitable``,
        ``current_speed``, ``current_bearing``, ``tidal_*``.
    """
    from .food import productivity_statistics

    ocean = depth.notnull() & (depth > 0)
    ocean_np = np.asarray(ocean.values)
    prod, done = _monthly_maps(grid, depth, ocean, chl_sat, cloud_fraction, ice_thickness,
                               ice_cover, suess_cap=suess_cap, workers=workers)
    annual = done["annual"].astype("float64")
    stats = productivity_statistics(annual, ocean, grid["lat"], feeding_radius=feeding_radius,
                                    cost_of_living=cost_of_living)
    cur = _mean_currents(currents, ice_drift, grid, ocean_np, min_months=min_months,
                         coastal_boundary=coastal_boundary, coastal_width=coastal_width)

    coords = {"y": grid["y"], "x": grid["x"]}
    env = grid[["cell_area", "grid_convergence", "south_of_60"]].copy()
    env["depth"] = depth.assign_coords(coords)
    env["depth"].attrs.update({"units": "m", "positive": "down"})
    env["ocean"] = xr.DataArray(ocean_np, dims=("y", "x"), coords=coords, attrs={
        "long_name": "ocean cell (not land)",
        "provenance": depth.attrs.get("provenance", "") + "; ocean = depth > 0"})
    put = functools.partial(_put, env, coords)
    _put_production_maps(put, prod, done, cloud_fraction, ice_thickness, ice_cover)
    _put_energy_maps(env, put, prod, done, stats, suess_cap)
    for name in ("current_x", "current_y", "current_speed", "current_bearing"):
        put(name, cur[name].where(ocean), **cur[name].attrs)
    for name in ("tidal_speed", "tidal_axis", "tidal_flood", "tidal_ebb", "tidal_speed_std",
                 "tidal_axis_bearing", "tidal_excursion"):
        if name in tides:
            put(name, tides[name].where(ocean), **tides[name].attrs)
    return _with_grid_mapping_and_attrs(env, grid, stats, tides, attrs)


def _monthly_maps(grid: xr.Dataset, depth: xr.DataArray, ocean: xr.DataArray,
                  chl_sat: xr.DataArray, cloud_fraction: xr.DataArray,
                  ice_thickness: xr.DataArray, ice_cover: xr.DataArray | None, *,
                  suess_cap: bool, workers: int | None
                  ) -> tuple[xr.Dataset, dict[str, xr.DataArray]]:
    """The monthly NPP chain and its maps (time means, annual energy), computed in one pass.

    Returns the (lazy) output of :func:`.production.monthly_npp`, for the provenance, and
    the computed maps by key (``annual``, ``npp``, ``npp_std``, ``energy_std``, …, and
    ``cover`` when *ice_cover* is given).
    """
    from .food import annual_mean, seabed_energy
    from .production import monthly_npp

    lat = grid["lat"].drop_vars([c for c in ("lon", "lat") if c in grid["lat"].coords])
    if chl_sat.chunks is not None:
        lat = lat.chunk(dict(zip(("y", "x"), chl_sat.chunks[1:], strict=True)))
    prod = monthly_npp(chl_sat, cloud_fraction, ice_thickness, lat)
    depth_l = depth
    if chl_sat.chunks is not None:
        depth_l = depth.chunk(dict(zip(("y", "x"), chl_sat.chunks[1:], strict=True)))
    npp_m = prod["npp"].where(ocean)
    energy_m = seabed_energy(npp_m, depth_l, suess_cap=suess_cap)
    lazy = {
        "annual": annual_mean(energy_m),
        "npp": npp_m.mean("time"),
        "npp_std": npp_m.std("time"),
        "energy_std": energy_m.std("time"),
        "npp_ocean": prod["npp_ocean"].where(ocean).mean("time"),
        "npp_ice": prod["npp_ice"].where(ocean).mean("time"),
        "chl_tot": prod["chl_tot"].where(ocean).mean("time"),
        "chl_ice": prod["chl_ice"].where(ocean).mean("time"),
        "par": prod["par"].where(ocean).mean("time"),
        "cloud": cloud_fraction.mean("time"),
        "ice": ice_thickness.where(ocean).mean("time"),
        "ice_std": ice_thickness.where(ocean).std("time"),
    }
    if ice_cover is not None:
        lazy["cover"] = ice_cover.where(ocean).mean("time")
    keys = list(lazy)
    return prod, dict(zip(keys, _compute([lazy[k] for k in keys], workers), strict=True))


def _mean_currents(currents: xr.Dataset, ice_drift: xr.Dataset | None, grid: xr.Dataset,
                   ocean_np: BoolArray, *, min_months: int, coastal_boundary: bool,
                   coastal_width: float) -> xr.Dataset:
    """Long-term mean current in grid axes, with the coastal boundary when asked."""
    from .currents import coast_distance_of, mean_grid_currents, with_coastal_boundary

    cur = mean_grid_currents(currents, ice_drift, convergence=grid, min_months=min_months)
    if coastal_boundary:
        res = abs(float(grid["x"][1] - grid["x"][0]))
        cur = with_coastal_boundary(cur, coast_distance_of(ocean_np, res), convergence=grid,
                                    width=coastal_width)
    return cur


def _put(env: xr.Dataset, coords: Mapping[str, xr.DataArray], name: str, da_: xr.DataArray,
         /, **attrs: object) -> None:
    """``env[name] = da_`` on the grid's coordinates (other coordinates dropped), with *attrs*."""
    da_ = da_.drop_vars([c for c in da_.coords if c not in da_.dims], errors="ignore")
    env[name] = da_.assign_coords({k: v for k, v in coords.items() if k in da_.dims})
    env[name].attrs = attrs


def _put_production_maps(put: Callable[..., None], prod: xr.Dataset,
                         done: Mapping[str, xr.DataArray], cloud_fraction: xr.DataArray,
                         ice_thickness: xr.DataArray, ice_cover: xr.DataArray | None) -> None:
    """The NPP, chlorophyll, PAR, cloud and ice maps (means of the months) of ENV.nc."""
    npp_prov = prod["npp"].attrs["provenance"]
    put("npp", done["npp"], long_name="net primary production (combined ocean and sea ice), "
        "mean of all months", units="g m-2 d-1",
        standard_name="net_primary_productivity_of_biomass_expressed_as_carbon",
        provenance=npp_prov + "; mean of all months")
    put("npp_std", done["npp_std"], long_name="standard deviation of the monthly NPP",
        units="g m-2 d-1", provenance=npp_prov + "; std of all months")
    put("npp_ocean", done["npp_ocean"], long_name="ocean NPP, mean of the months observed",
        units="g m-2 d-1", provenance=prod["npp_ocean"].attrs["provenance"])
    put("npp_ice", done["npp_ice"], long_name="sea-ice algae NPP, mean of all months",
        units="g m-2 d-1", provenance=prod["npp_ice"].attrs["provenance"])
    put("chl_tot_mean", done["chl_tot"], long_name="column chlorophyll (ocean), mean",
        units="mg m-2", provenance=prod["chl_tot"].attrs["provenance"])
    put("chl_ice_mean", done["chl_ice"], long_name="effective ice-algae chlorophyll, mean",
        units="mg m-2", provenance=prod["chl_ice"].attrs["provenance"])
    put("par_mean", done["par"], long_name="PAR at the sea surface, mean of the monthly "
        "daily sums", units="J m-2 d-1", provenance=prod["par"].attrs["provenance"])
    put("cloud_fraction_mean", done["cloud"], long_name="cloud fraction, mean", units="1",
        provenance=cloud_fraction.attrs.get("provenance", "") + "; mean")
    put("ice_thickness_mean", done["ice"], long_name="effective sea-ice thickness, mean",
        units="m", provenance=ice_thickness.attrs.get("provenance", "") + "; mean")
    put("ice_thickness_std", done["ice_std"], long_name="effective sea-ice thickness, "
        "standard deviation of the months", units="m",
        provenance=ice_thickness.attrs.get("provenance", "") + "; std")
    if ice_cover is not None and "cover" in done:  # done has it with an ice cover
        put("ice_cover_mean", done["cover"], long_name="sea-ice cover, mean", units="1",
            provenance=ice_cover.attrs.get("provenance", "") + "; mean")


def _put_energy_maps(env: xr.Dataset, put: Callable[..., None], prod: xr.Dataset,
                     done: Mapping[str, xr.DataArray], stats: xr.Dataset,
                     suess_cap: bool) -> None:
    """Seabed energy (mean, std, max / mean / min year, annual) and habitability of ENV.nc."""
    from .food import seabed_energy

    npp_prov = prod["npp"].attrs["provenance"]
    eprov = stats["seabed_energy_mean"].attrs["provenance"]
    energy_mean = seabed_energy(env["npp"], env["depth"], suess_cap=suess_cap)
    put("seabed_energy", energy_mean, long_name="energy of organic matter reaching the seabed "
        "(mean over the years)", units="cal m-2 d-1",
        provenance=energy_mean.attrs["provenance"] + " of the mean NPP (= mean of the annual "
        "means); " + npp_prov)
    put("seabed_energy_std", done["energy_std"], long_name="standard deviation of the monthly "
        "seabed energy", units="cal m-2 d-1", provenance=eprov)
    for stat in ("max", "mean", "min"):
        put(f"seabed_energy_{stat}", stats[f"seabed_energy_{stat}"],
            long_name=f"{stat} over years of the annual mean seabed energy",
            units="cal m-2 d-1", provenance=eprov + "; " + npp_prov)
    env["seabed_energy_annual"] = stats["seabed_energy_annual"].astype("float32").drop_vars(
        [c for c in ("lon", "lat") if c in stats["seabed_energy_annual"].coords])
    env["seabed_energy_annual"].attrs = {
        "long_name": "annual mean seabed energy", "units": "cal m-2 d-1",
        "provenance": eprov + "; " + npp_prov}
    for name in ("habitable_share", "habitable_share_south_of_60"):
        env[name] = stats[name].astype(float)
        env[name].attrs = dict(stats[name].attrs)
    put("years_habitable", stats["years_habitable"],
        **stats["years_habitable"].attrs)
    env["year"].attrs = {"long_name": "calendar year", "units": "1"}


def _with_grid_mapping_and_attrs(env: xr.Dataset, grid: xr.Dataset, stats: xr.Dataset,
                                 tides: xr.Dataset, attrs: dict | None) -> xr.Dataset:
    """*env* with the grid mapping on its (y, x) maps, ``lon``/``lat`` and the global attributes."""
    for name in env.data_vars:
        if env[name].dims[-2:] == ("y", "x"):
            env[name].attrs["grid_mapping"] = "spatial_ref"
        env[name].encoding.pop("grid_mapping", None)
    env = env.assign_coords(lon=grid["lon"], lat=grid["lat"])
    env.attrs = {
        "title": "FeatherStar environment (ENV.nc)", "Conventions": "CF-1.8",
        "resolution": grid.attrs["resolution"], "half_width": grid.attrs["half_width"],
        "habitability_threshold": stats.attrs["habitability_threshold"],
        "references": "thesis Sec 4.7, 5.7; SPEC section 8",
        "featherstar_version": __version__,
        **{k: stats.attrs[k] for k in ("most_productive_year", "least_productive_year")
           if k in stats.attrs},
        **(attrs or {}),
    }
    for key in ("tide_constituents", "tide_window", "tide_n_times"):
        if key in tides.attrs:
            env.attrs[key] = tides.attrs[key]
    return env
