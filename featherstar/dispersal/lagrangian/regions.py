"""The connectivity product: cell-to-cell and region-to-region matrices.

:func:`connectivity_dataset` turns a :class:`~.connectivity.Footprints` matrix into the
product connectivity studies publish: the sparse cell-to-cell links (source, target,
first-visit days, share of the source's particles) and a matrix aggregated over regions —
the named Antarctic sectors (:data:`~featherstar.dispersal.outputs.NAMED_SECTORS`) by
default, or the polygons of a GeoJSON file (:func:`geojson_regions`, e.g. marine protected
areas). :func:`plot_region_matrix` draws the region matrix as a heat map and
:func:`write_connectivity` writes CONN.nc, its figure and its JSON atomically.

Region matrix (sources and targets are the habitable cells of the footprints):

* ``region_connected_share[A, B]`` — share of A's source cells whose footprint reaches at
  least one cell of B (1);
* ``region_first_visit_days[A, B]`` — earliest first visit of B by larvae from A, d (NaN:
  never within the pelagic days);
* ``region_sources[A]`` — number of source cells in A;
* with the years axis (:func:`with_years`, ``featherstar connectivity --env-years each``):
  ``region_connected_share_by_year[year, A, B]``, the matrix of every year on that year's
  habitat (the footprints restricted to it), and ``region_link_share_of_years[A, B]``, the
  share of the years in which the link A → B exists (:func:`link_share_of_years`).

The layout of CONN.nc, CONN.png and CONN.json is recorded in docs/decisions.md
("Connectivity product").
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from ... import __version__
from ..._typing import ArrayLike, FloatArray, IntArray, PathLike
from ...errors import InputError
from ...io import atomic_path, write_json_atomic
from .connectivity import Footprints

if TYPE_CHECKING:
    from shapely.geometry.base import BaseGeometry

__all__ = [
    "connectivity_dataset",
    "geojson_regions",
    "link_share_of_years",
    "plot_region_matrix",
    "region_matrix",
    "sector_regions",
    "with_years",
    "write_connectivity",
    "yearly_region_matrices",
]


def sector_regions(env: xr.Dataset) -> tuple[list[str], np.ndarray]:
    """The named Southern Ocean sectors as (names, (n, ny, nx) bool masks)."""
    from ..outputs import NAMED_SECTORS, _in_sector

    lon = np.asarray(env["lon"].transpose("y", "x").values, dtype=float)
    names = list(NAMED_SECTORS)
    return names, np.stack([_in_sector(lon, *NAMED_SECTORS[k]) for k in names])


def _crs_of(doc: dict, source: PathLike) -> str:
    crs = doc.get("crs")
    if crs is None:
        return "EPSG:4326"          # RFC 7946: GeoJSON is WGS 84 longitude, latitude
    name = str((crs.get("properties") or {}).get("name", "")) if isinstance(crs, dict) else ""
    if name.endswith(("3031", "EPSG::3031")):
        return "EPSG:3031"
    if name.endswith(("4326", "CRS84")):
        return "EPSG:4326"
    raise InputError(f"unsupported CRS {name or crs!r}", source=source, variable="crs",
                     fix="give the polygons in EPSG:4326 (longitude, latitude) or EPSG:3031")


def geojson_regions(path: PathLike, env: xr.Dataset) -> tuple[list[str], np.ndarray]:
    """Regions from the Polygon/MultiPolygon features of a GeoJSON file.

    Parameters
    ----------
    path : str or path
        GeoJSON (FeatureCollection, Feature or bare geometry) in EPSG:4326 (default of RFC
        7946; longitude, latitude in degrees) or EPSG:3031 (declared by a ``crs`` member,
        e.g. ``"urn:ogc:def:crs:EPSG::3031"``; metres). A feature's name is its
        ``name``/``NAME`` property (else ``region <k>``).
    env : xarray.Dataset
        The grid (cell centres ``x``, ``y``, ``lon``, ``lat``).

    Returns
    -------
    names : list of str
    masks : numpy.ndarray of bool
        (n_regions, ny, nx): cells whose centre lies inside each region.

    Raises
    ------
    InputError
        Unreadable JSON, a geometry that is not a polygon, an unsupported CRS, coordinates
        that are not degrees in EPSG:4326, or no polygon at all.
    """
    import shapely

    from ...validation import read_text

    path = Path(path)
    fix = "give a GeoJSON FeatureCollection of polygons"
    try:
        doc = json.loads(read_text(path, what="regions file", fix=fix))
    except ValueError as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"not JSON ({exc})", source=path, fix=fix) from None
    if not isinstance(doc, dict):
        raise InputError("not a GeoJSON object", source=path, fix=fix)
    crs = _crs_of(doc, path)
    kind = doc.get("type")
    features = (doc.get("features") if kind == "FeatureCollection" else
                [doc] if kind == "Feature" else [{"geometry": doc, "properties": {}}])
    if not isinstance(features, list):
        raise InputError(f"must be an array of features, got {_short(features)}", source=path,
                         variable="features", fix=fix)
    names, geoms = [], []
    for k, feat in enumerate(features):
        names.append(_region_name(feat, k, path))
        geoms.append(_polygon(feat, k, path, fix))
    if not geoms:
        raise InputError("no polygon found", source=path,
                         fix="give a FeatureCollection with Polygon features")
    if crs == "EPSG:4326":
        lo, la, hi, ha = np.array([g.bounds for g in geoms]).T
        if lo.min() < -180 or hi.max() > 360 or la.min() < -90 or ha.max() > 90:
            raise InputError("coordinates are not longitude/latitude degrees", source=path,
                             variable="crs", fix="declare \"crs\": EPSG:3031 for metres, or "
                             "give EPSG:4326 degrees")
        px = np.asarray(env["lon"].transpose("y", "x").values, dtype=float)
        py = np.asarray(env["lat"].transpose("y", "x").values, dtype=float)
    else:
        px, py = np.meshgrid(env["x"].values, env["y"].values)
    masks = np.stack([shapely.contains_xy(g, px, py) | (
        crs == "EPSG:4326" and shapely.contains_xy(g, px % 360.0, py)) for g in geoms])
    return names, masks


def _short(value: object) -> str:
    text = json.dumps(value) if not isinstance(value, str) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _leaves(value: object) -> list:
    """The non-list items of the nested lists *value* (the numbers of GeoJSON coordinates)."""
    if isinstance(value, list):
        return [leaf for item in value for leaf in _leaves(item)]
    return [value]


def _region_name(feat: object, k: int, path: Path) -> str:
    if not isinstance(feat, dict):
        raise InputError(f"must be a GeoJSON Feature object, got {_short(feat)}", source=path,
                         variable=f"features[{k}]",
                         fix='give {"type": "Feature", "geometry": {...}, "properties": {...}}')
    props = feat.get("properties") or {}
    if not isinstance(props, dict):
        raise InputError(f"must be an object, got {_short(props)}", source=path,
                         variable=f"features[{k}].properties", fix='give {"name": "..."}')
    return str(props.get("name") or props.get("NAME") or f"region {k + 1}")


def _polygon(feat: dict, k: int, path: Path, fix: str) -> BaseGeometry:
    """The shapely polygon of feature *k*: a Polygon/MultiPolygon of finite coordinates."""
    from shapely.geometry import shape as to_shape
    from shapely.validation import explain_validity

    geom = feat.get("geometry")
    kind = geom.get("type") if isinstance(geom, dict) else None
    if kind not in ("Polygon", "MultiPolygon"):
        got = repr(kind) if kind is not None else _short(geom)
        raise InputError(f"feature {k} is a {got}, not a polygon", source=path,
                         variable=f"features[{k}].geometry",
                         fix="give only Polygon or MultiPolygon features")
    assert isinstance(geom, dict), "only a dict geometry has a polygon type"
    leaves = _leaves(geom.get("coordinates"))
    if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in leaves):
        bad = next(v for v in leaves if not isinstance(v, int | float) or isinstance(v, bool))
        raise InputError(f"feature {k}: invalid polygon coordinates (got {_short(bad)})",
                         source=path, variable=f"features[{k}].geometry.coordinates",
                         fix="give rings of [x, y] number pairs, first = last")
    if not np.isfinite(np.array(leaves, dtype=float)).all():
        raise InputError(f"feature {k}: coordinates must be finite numbers", source=path,
                         variable=f"features[{k}].geometry.coordinates", fix=fix)
    try:
        g = to_shape(geom)
    except Exception as exc:  # noqa: BLE001 - shapely raises several types
        raise InputError(f"feature {k}: invalid polygon coordinates ({exc})", source=path,
                         variable=f"features[{k}].geometry",
                         fix="give rings of [x, y] number pairs, first = last") from None
    if g.is_empty:
        raise InputError(f"feature {k}: empty polygon", source=path,
                         variable=f"features[{k}].geometry", fix=fix)
    if not g.is_valid:
        raise InputError(f"feature {k}: invalid polygon ({explain_validity(g)})",
                         source=path, variable=f"features[{k}].geometry",
                         fix="fix the ring (no self-intersection), e.g. with shapely's "
                         "make_valid")
    return g


def region_cells(names: Sequence[str], masks: np.ndarray, habitable: np.ndarray, *,
                 source: PathLike | None = None) -> list[int]:
    """Habitable cells of each region; a region without one is named in a warning.

    Parameters
    ----------
    names : sequence of str
    masks : numpy.ndarray of bool
        (n_regions, ny, nx).
    habitable : numpy.ndarray of bool
        (ny, nx) habitable cells (the footprint sources).
    source : str or path, optional
        The regions file, for messages.

    Returns
    -------
    list of int

    Raises
    ------
    InputError
        No region holds a habitable cell of the grid (the matrix would be empty).

    Warns
    -----
    UserWarning
        A region holds no cell of the grid, or no habitable one.
    """
    import warnings

    counts = [int(np.count_nonzero(m & habitable)) for m in masks]
    if not any(counts):
        raise InputError(f"no region holds a habitable cell of the grid ({len(names)} "
                         "regions)", source=source, variable="regions",
                         fix="check the CRS and that the polygons overlap the environment")
    for name, mask, n in zip(names, masks, counts, strict=True):
        if n == 0:
            what = "no habitable cell" if mask.any() else "no cell of the grid"
            where = f"{source}: " if source is not None else ""
            warnings.warn(f"{where}region {name!r} holds {what}: its rows and columns are "
                          "empty", UserWarning, stacklevel=2)
    return counts


def region_matrix(fp: Footprints, masks: np.ndarray) -> tuple[FloatArray, FloatArray, IntArray]:
    """(connected share (R, R), first-visit days (R, R), sources per region (R,))."""
    n_reg = masks.shape[0]
    flat = masks.reshape(n_reg, -1)
    src, tgt, days, _ = fp.rows(fp.sources)
    src_mask = np.zeros(fp.n_nodes, dtype=bool)
    src_mask[fp.sources] = True
    n_src = (flat & src_mask[None]).sum(axis=1)
    share = np.full((n_reg, n_reg), np.nan)
    first = np.full((n_reg, n_reg), np.nan)
    for b in range(n_reg):
        sel = flat[b][tgt]
        best = np.full(fp.n_nodes, np.inf)
        np.minimum.at(best, src[sel], days[sel].astype(np.float64))
        for a in range(n_reg):
            pick = flat[a] & src_mask
            if n_src[a]:
                share[a, b] = np.isfinite(best[pick]).sum() / n_src[a]
                low = best[pick].min()
                first[a, b] = low if np.isfinite(low) else np.nan
    return share, first, n_src


def link_share_of_years(matrices: ArrayLike, *, threshold: float = 0.0) -> FloatArray:
    """Share of the years in which each region link i → j exists.

    Parameters
    ----------
    matrices : array_like
        (n_years, R, R) per-year region matrices, e.g. ``region_connected_share`` of every
        year (:func:`yearly_region_matrices`); NaN (a region without habitat that year)
        counts as no link.
    threshold : float, optional
        A link exists in a year when its value is above this (0: any connection).

    Returns
    -------
    numpy.ndarray
        (R, R) fraction of the years, 0-1.

    Raises
    ------
    InputError
        For anything but a non-empty stack of square matrices.
    """
    m = np.asarray(matrices, dtype=float)
    if m.ndim != 3 or m.shape[0] == 0 or m.shape[1] != m.shape[2]:
        raise InputError(f"expected (years, R, R) matrices, got shape {m.shape}",
                         variable="matrices", fix="stack one square region matrix per year")
    with np.errstate(invalid="ignore"):
        exists = np.nan_to_num(m, nan=-np.inf) > threshold
    return exists.mean(axis=0)


def yearly_region_matrices(fp: Footprints, habitat: np.ndarray, masks: np.ndarray
                           ) -> tuple[FloatArray, FloatArray]:
    """Region matrices of every year, each computed on that year's habitat.

    Parameters
    ----------
    fp : Footprints
        Footprints of the cells habitable in any year (:func:`.footprint_targets`).
    habitat : numpy.ndarray of bool
        (n_years, ny, nx) habitable cells of each year; the footprints are restricted to
        them (:meth:`.Footprints.restricted`: sources and settlement cells of that year).
    masks : numpy.ndarray of bool
        (R, ny, nx) region masks.

    Returns
    -------
    connected_share, first_visit_days : numpy.ndarray
        (n_years, R, R) each, as :func:`region_matrix`.
    """
    habitat = np.asarray(habitat, dtype=bool)
    out = [region_matrix(fp.restricted(h), masks)[:2] for h in habitat]
    return np.stack([o[0] for o in out]), np.stack([o[1] for o in out])


def connectivity_dataset(fp: Footprints, env: xr.Dataset, names: Sequence[str],
                         masks: np.ndarray, *,
                         region_source: str = "named sectors") -> xr.Dataset:
    """CONN.nc: the sparse cell-to-cell links and the region matrix (CF attributes, CRS).

    Parameters
    ----------
    fp : Footprints
        Footprints of the habitable cells.
    env : xarray.Dataset
        Their environment (grid, CRS).
    names : list of str
        Region names.
    masks : numpy.ndarray of bool
        (n_regions, ny, nx) region masks.
    region_source : str, optional
        Where the regions came from (stored in the attributes).

    Returns
    -------
    xarray.Dataset
        Dims ``link`` (cell-to-cell entries, sorted by source), ``region_source``,
        ``region_target`` and the grid (y, x): ``source``/``target`` (flat cell index
        row·nx + col), ``source_row``, ``source_col``, ``target_row``, ``target_col``,
        ``first_visit_days`` (d), ``share`` (1); ``region_connected_share``,
        ``region_first_visit_days`` (d), ``region_sources``; ``region`` (y, x; index of the
        first region holding the cell, −1 none) and ``habitable`` (y, x) with
        ``grid_mapping = spatial_ref``.
    """
    from ...environment.grid import provenance
    from ..reach import _empty_like_grid

    ny, nx = fp.shape
    src, tgt, days, share = fp.rows(fp.sources)
    c_share, c_first, n_src = region_matrix(fp, masks)
    p = fp.params
    prov = provenance(
        f"featherstar.dispersal.lagrangian (featherstar {__version__})",
        processing=f"RK4 particle tracking, {p['particles_per_cell']} particles per habitable "
                   f"cell, dt {p['dt_seconds']:g} s, {p['pelagic_days']:g} d, tides "
                   f"{'on' if p['tides'] else 'off'} (Eq 4.98-4.101); environment "
                   f"{env.attrs.get('title', 'ENV.nc')} sha256 "
                   f"{p['environment_fingerprint'][:16]}")
    out = _empty_like_grid(env)
    link = {"grid_mapping": "spatial_ref"}
    out["source"] = ("link", src.astype(np.int64), {
        "long_name": "source cell (flat index row * nx + col)", **link})
    out["target"] = ("link", tgt.astype(np.int64), {
        "long_name": "target cell (flat index row * nx + col)", **link})
    for name, idx in (("source_row", src // nx), ("source_col", src % nx),
                      ("target_row", tgt // nx), ("target_col", tgt % nx)):
        out[name] = ("link", idx.astype(np.int32), {"long_name": name.replace("_", " ")})
    out["first_visit_days"] = ("link", days, {
        "long_name": "first visit of the target by the source's larvae", "units": "d"})
    out["share"] = ("link", share, {
        "long_name": "share of the source's particles that visit the target", "units": "1"})
    out = out.assign_coords(region_source=("region_source", list(names)),
                            region_target=("region_target", list(names)))
    dims = ("region_source", "region_target")
    out["region_connected_share"] = (dims, c_share, {
        "long_name": "share of the source region's cells whose larvae reach the target region",
        "units": "1"})
    out["region_first_visit_days"] = (dims, c_first, {
        "long_name": "earliest first visit of the target region from the source region",
        "units": "d"})
    out["region_sources"] = ("region_source", n_src.astype(np.int64), {
        "long_name": "habitable source cells in the region"})
    first_region = np.where(masks.any(axis=0), np.argmax(masks, axis=0), -1).astype(np.int16)
    out["region"] = (("y", "x"), first_region, {
        "long_name": "index of the (first) region holding the cell, -1 none",
        "grid_mapping": "spatial_ref"})
    hab = np.zeros(ny * nx, dtype=np.int8)
    hab[fp.sources] = 1
    out["habitable"] = (("y", "x"), hab.reshape(ny, nx), {
        "long_name": "source (habitable) cell", "flag_values": np.array([0, 1], np.int8),
        "grid_mapping": "spatial_ref"})
    out.attrs.update({
        "title": "FeatherStar larval connectivity (Lagrangian footprints)",
        "Conventions": "CF-1.8", "regions": region_source,
        "footprint_parameters": json.dumps(p, sort_keys=True),
        "references": "thesis Sec 4.7.3, 4.8 (Eq 4.98-4.101); SPEC section 9; Lange & van "
                      "Sebille (2017) GMD 10, 4175; Delandmeter & van Sebille (2019) GMD 12, "
                      "3571",
        "provenance": prov,
    })
    return out


def with_years(conn: xr.Dataset, years: Sequence[int], connected_share: ArrayLike
               ) -> xr.Dataset:
    """CONN.nc with the years axis: each year's region matrix and the share of years.

    Parameters
    ----------
    conn : xarray.Dataset
        Result of :func:`connectivity_dataset` (on the cells habitable in any year).
    years : sequence of int
        The environment years.
    connected_share : array_like
        (n_years, R, R) ``region_connected_share`` of each year on its own habitat
        (:func:`yearly_region_matrices`).

    Returns
    -------
    xarray.Dataset
        *conn* with ``region_connected_share_by_year`` (env_year, region_source,
        region_target) and ``region_link_share_of_years`` (region_source, region_target;
        :func:`link_share_of_years`).
    """
    share = np.asarray(connected_share, dtype=float)
    dims = ("region_source", "region_target")
    out = conn.assign_coords(env_year=("env_year", np.asarray(years, dtype=np.int64)))
    out["region_connected_share_by_year"] = (("env_year", *dims), share, {
        "long_name": "region_connected_share on the habitat of the year", "units": "1"})
    out["region_link_share_of_years"] = (dims, link_share_of_years(share), {
        "long_name": "share of the years in which larvae from the source region reach the "
                     "target region (both on that year's habitat)", "units": "1"})
    return out


def plot_region_matrix(conn: xr.Dataset, path: PathLike) -> Path:
    """Heat map of ``region_connected_share`` (PNG, written atomically)."""
    from matplotlib.figure import Figure  # no pyplot: the caller's backend is left alone

    names = [str(v) for v in conn["region_source"].values]
    m = np.asarray(conn["region_connected_share"].values, dtype=float)
    size = max(4.0, 0.7 * len(names) + 2.5)
    fig = Figure(figsize=(size + 1.0, size))
    ax = fig.subplots()
    im = ax.imshow(m, vmin=0.0, vmax=1.0, cmap="viridis")
    ax.set_xticks(range(len(names)), names, rotation=45, ha="right")
    ax.set_yticks(range(len(names)), names)
    ax.set_xlabel("target region")
    ax.set_ylabel("source region")
    if len(names) <= 12:
        for (i, j), v in np.ndenumerate(m):
            if np.isfinite(v):
                ax.text(j, i, f"{v:.2f}", ha="center", va="center",
                        color="white" if v < 0.6 else "black", fontsize=8)
    p = json.loads(conn.attrs["footprint_parameters"])
    ax.set_title(f"Larval connectivity, {p['pelagic_days']:g} d drift")
    fig.colorbar(im, ax=ax, label="share of source cells reaching the target")
    fig.tight_layout()
    path = Path(path)
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    return path


def write_connectivity(conn: xr.Dataset, path: PathLike) -> list[Path]:
    """Write CONN.nc, CONN.png (heat map) and CONN.json (region matrix), atomically."""
    path = Path(path)
    ds = conn.copy()
    for name in ds.variables:
        ds[name].encoding = {}
    enc = {k: {"zlib": True} for k in ("source", "target", "source_row", "source_col",
                                       "target_row", "target_col", "first_visit_days",
                                       "share")}
    with atomic_path(path, suffix=".nc") as tmp:
        ds.to_netcdf(tmp, encoding=enc)
    png = plot_region_matrix(conn, path.with_suffix(".png"))

    def clean(a: np.ndarray) -> list[list[float | None]]:
        return [[None if not np.isfinite(v) else float(v) for v in row] for row in a]

    doc = {
        "regions": [str(v) for v in conn["region_source"].values],
        "region_sources": [int(v) for v in conn["region_sources"].values],
        "connected_share": clean(conn["region_connected_share"].values),
        "first_visit_days": clean(conn["region_first_visit_days"].values),
        "links": int(conn.sizes["link"]),
        "footprint_parameters": json.loads(conn.attrs["footprint_parameters"]),
        "regions_from": conn.attrs["regions"],
    }
    if "region_link_share_of_years" in conn:
        doc["years"] = [int(y) for y in conn["env_year"].values]
        doc["link_share_of_years"] = clean(conn["region_link_share_of_years"].values)
        doc["connected_share_by_year"] = [
            clean(m) for m in conn["region_connected_share_by_year"].values]
    js = write_json_atomic(path.with_suffix(".json"), doc)
    return [path, png, js]
