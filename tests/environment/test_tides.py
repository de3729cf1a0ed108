"""Tidal currents from synthetic harmonic constants through pyTMD (no model files)."""

import numpy as np
import pytest
import pyTMD.constituents
import pyTMD.predict
import xarray as xr

from featherstar.environment import tides
from featherstar.errors import InputError

X = np.array([-1.0e6, 0.0, 1.0e6])
Y = np.array([1.5e6, 0.5e6, -0.5e6])
COORDS = {"y": Y, "x": X}


def field(value, units="m^2/s"):
    return xr.DataArray(np.broadcast_to(np.asarray(value, complex), (3, 3)).copy(),
                        dims=("y", "x"), coords=COORDS, attrs={"units": units})


def constants(values, units="m^2/s"):
    """pyTMD-style Dataset: one complex (y, x) variable per constituent."""
    return xr.Dataset({c: field(v, units) for c, v in values.items()},
                      attrs={"source": "synthetic"})


def depth_field(value=100.0):
    return xr.DataArray(np.broadcast_to(np.asarray(value, float), (3, 3)).copy(),
                        dims=("y", "x"), coords=COORDS, attrs={"units": "m"})


ZERO_GAMMA = xr.DataArray(np.zeros((3, 3)), dims=("y", "x"), coords=COORDS)


def mean_nodal_factor(constituent, times=None):
    t = tides.tide_time(tides.prediction_times() if times is None else times)
    _, pf, _ = pyTMD.constituents.arguments(t + 48622.0, [constituent], corrections="OTIS")
    return float(np.mean(pf))


# ------------------------------------------------------------------ small functions
def test_tidal_excursion_is_687_5_m_at_0_1_m_per_s():
    assert tides.tidal_excursion(0.1) == pytest.approx(687.5, abs=0.1)
    assert tides.tidal_excursion(0.1) == pytest.approx(0.1 * 43200.0 / (2 * np.pi))
    assert tides.C_SEMIDIURNAL == pytest.approx(2 * np.pi / 43200.0)


def test_prediction_times_are_28_days_hourly_in_january_2018():
    t = tides.prediction_times()
    assert t.size == 672
    assert t[0] == np.datetime64("2018-01-01T00:00")
    assert t[-1] == np.datetime64("2018-01-28T23:00")
    assert tides.tide_time(t[:1])[0] == pytest.approx(9497.0)  # days since 1992-01-01


def test_transports_are_divided_by_the_grid_depth():
    d = xr.DataArray([[50.0, 0.0, np.nan]], dims=("y", "x"))
    u = tides.transports_to_velocity(xr.DataArray([[10.0, 10.0, 10.0]], dims=("y", "x")), d)
    assert float(u[0, 0]) == pytest.approx(0.2)
    assert np.isnan(u[0, 1]) and np.isnan(u[0, 2])


def test_shallow_cells_are_divided_by_the_bounded_depth():
    """A 1 m deep cell gets at most transport / h_min, not transport / 1 m (SPEC §8)."""
    d = xr.DataArray([[1.0, 5.0, 10.0, 40.0]], dims=("y", "x"))
    q = xr.DataArray([[2.0, 2.0, 2.0, 2.0]], dims=("y", "x"))
    u = tides.transports_to_velocity(q, d)
    h_min = tides.MIN_TIDAL_DEPTH
    np.testing.assert_allclose(u.values, [[2.0 / h_min, 2.0 / h_min, 2.0 / h_min, 2.0 / 40.0]])
    np.testing.assert_allclose(tides.transports_to_velocity(q, d, min_depth=0.0).values,
                               [[2.0, 0.4, 0.2, 0.05]])
    with pytest.raises(InputError):
        tides.bounded_depth(d, -1.0)
    # the whole prediction honours it: an M2 transport over 1 m and over h_min give one speed
    tu, tv = constants({"m2": 3.0}), constants({"m2": 0.0})
    depth = depth_field([[1.0, h_min, 3.0 * h_min]] * 3)
    out = tides.tidal_fields(tu, tv, depth, infer_minor=False)
    s = out["tidal_speed"].values
    assert s[0, 0] == pytest.approx(s[0, 1], rel=1e-9)
    assert s[0, 0] == pytest.approx(3.0 * s[0, 2], rel=1e-6)
    assert s[0, 0] <= 3.0 / h_min * 1.05  # the bounded value (x the M2 nodal factor)
    assert "bounded below" in out["tidal_speed"].attrs["provenance"]


def test_principal_axis_of_a_rectilinear_series():
    t = np.linspace(0, 10, 500)
    ang = np.deg2rad(-60.0)
    s = np.cos(t)
    assert tides.principal_axis(s * np.cos(ang), s * np.sin(ang)) == pytest.approx(ang)
    # the axis is undirected: 120 deg is reported as -60 deg
    ang2 = np.deg2rad(120.0)
    assert tides.principal_axis(s * np.cos(ang2), s * np.sin(ang2)) == pytest.approx(ang)


def test_unknown_constituent_is_an_error():
    with pytest.raises(InputError, match="constituent"):
        tides.harmonic_basis(tides.prediction_times()[:3], ["m2", "zz9"])


# ------------------------------------------------------------------ against pyTMD
@pytest.mark.parametrize("infer_minor", [False, True])
def test_prediction_reproduces_pytmd_time_series(infer_minor):
    rng = np.random.default_rng(3)
    cons = list(tides.THESIS_CONSTITUENTS)
    hu = {c: rng.normal(size=(3, 3)) + 1j * rng.normal(size=(3, 3)) for c in cons}
    hv = {c: rng.normal(size=(3, 3)) + 1j * rng.normal(size=(3, 3)) for c in cons}
    tu = xr.Dataset({c: xr.DataArray(v, dims=("y", "x"), coords=COORDS,
                                     attrs={"units": "m^2/s"}) for c, v in hu.items()})
    tv = xr.Dataset({c: xr.DataArray(v, dims=("y", "x"), coords=COORDS,
                                     attrs={"units": "m^2/s"}) for c, v in hv.items()})
    depth = depth_field(np.arange(1.0, 10.0).reshape(3, 3) * 100.0)
    times = tides.prediction_times(days=3)
    got = tides.predict_tidal_currents(tu, tv, depth, times=times, convergence=ZERO_GAMMA,
                                       infer_minor=infer_minor)
    t = tides.tide_time(times)
    for comp, ds in (("u_x", tu), ("u_y", tv)):
        vel = ds / depth
        ref = pyTMD.predict.time_series(t, vel, corrections="OTIS")
        if infer_minor:
            ref = ref + pyTMD.predict.infer_minor(t, vel, corrections="OTIS")
        ref = ref.transpose("time", "y", "x").values
        assert np.abs(got[comp].values - ref).max() < 1e-10 * np.abs(ref).max()


# ------------------------------------------------------------------ analytic M2
@pytest.mark.parametrize("direction_deg", [0.0, 30.0, 75.0, 140.0])
def test_single_m2_maxima_equal_amplitude_and_axis_equals_direction(direction_deg):
    amp, d = 0.4, 250.0  # m s-1, m
    a = np.deg2rad(direction_deg)  # counter-clockwise from east
    phase = np.deg2rad(40.0)
    tu = constants({"m2": amp * d * np.cos(a) * np.exp(-1j * phase)})
    tv = constants({"m2": amp * d * np.sin(a) * np.exp(-1j * phase)})
    out = tides.tidal_fields(tu, tv, depth_field(d), infer_minor=False)
    expected = amp * mean_nodal_factor("m2")
    for name in ("tidal_flood", "tidal_ebb", "tidal_speed"):
        assert np.allclose(out[name], expected, rtol=2e-3), name
    assert np.all(out["tidal_speed_std"] < 1e-3 * expected)
    # principal axis in grid axes = direction rotated by the grid convergence
    xx, yy = np.meshgrid(X, Y)
    gamma = np.arctan2(-xx, yy)
    axis_expected = a + gamma
    diff = 2.0 * (out["tidal_axis"].values - axis_expected)  # axes are modulo pi
    assert np.allclose(np.angle(np.exp(1j * diff)), 0.0, atol=1e-6)
    assert np.all(out["tidal_axis"] >= -np.pi / 2) and np.all(out["tidal_axis"] < np.pi / 2)
    # compass bearing of the axis = 90 - direction (mod 180)
    bearing = (90.0 - direction_deg) % 180.0
    assert np.allclose(out["tidal_axis_bearing"].values % 180.0, bearing, atol=1e-6)
    assert np.allclose(out["tidal_excursion"], out["tidal_speed"] / tides.C_SEMIDIURNAL)


def test_speed_scales_with_inverse_grid_depth():
    tu, tv = constants({"m2": 30.0}), constants({"m2": 0.0})
    depth = depth_field([[100.0, 200.0, 300.0]] * 3)
    out = tides.tidal_fields(tu, tv, depth, infer_minor=False)
    s = out["tidal_speed"].values
    assert s[0, 0] == pytest.approx(2 * s[0, 1], rel=1e-6)
    assert s[0, 0] == pytest.approx(3 * s[0, 2], rel=1e-6)
    assert s[0, 0] == pytest.approx(0.3 * mean_nodal_factor("m2"), rel=2e-3)


def test_half_cycle_count_of_m2_over_28_days():
    tu, tv = constants({"m2": 50.0}), constants({"m2": 0.0})
    ts = tides.predict_tidal_currents(tu, tv, depth_field(), infer_minor=False,
                                      convergence=ZERO_GAMMA)
    maxima, flood, _ = tides.half_cycle_maxima(ts["u_x"].values[:, 0, 0],
                                               ts["u_y"].values[:, 0, 0])
    n = int(np.isfinite(maxima).sum())
    full = 2 * 672 / 12.4206012  # half cycles in the window
    assert int(full) - 2 <= n <= int(full)
    assert abs(int(flood.sum()) - (n - int(flood.sum()))) <= 1  # floods and ebbs alternate


def test_flood_ebb_asymmetry_with_an_overtide():
    # M2 plus M4 in phase at the flood peak: floods stronger than ebbs
    tu = constants({"m2": 40.0, "m4": 10.0})
    tv = constants({"m2": 0.0, "m4": 0.0})
    out = tides.tidal_fields(tu, tv, depth_field(), convergence=ZERO_GAMMA,
                             infer_minor=False)
    flood, ebb = float(out["tidal_flood"][0, 0]), float(out["tidal_ebb"][0, 0])
    assert abs(flood - ebb) > 0.03
    assert float(out["tidal_speed"][0, 0]) == pytest.approx(0.5 * (flood + ebb))
    # the mean of maxima lies between the M2 amplitude minus and plus the M4 amplitude
    assert 0.3 < min(flood, ebb) and max(flood, ebb) < 0.55


def test_vectorised_statistics_match_a_loop_over_half_cycles():
    rng = np.random.default_rng(11)
    t = np.arange(300.0)
    n = 6
    w1, w2 = 2 * np.pi / 12.42, 2 * np.pi / 23.93
    ph = rng.uniform(0, 2 * np.pi, (4, n))
    amp = rng.uniform(0.05, 1.0, (4, n))
    u = amp[0] * np.cos(w1 * t[:, None] + ph[0]) + amp[1] * np.cos(w2 * t[:, None] + ph[1])
    v = amp[2] * np.cos(w1 * t[:, None] + ph[2]) + amp[3] * np.cos(w2 * t[:, None] + ph[3])
    stats = tides.tidal_statistics(u, v)
    for k in range(n):
        th = stats["axis"][k]
        w = u[:, k] * np.cos(th) + v[:, k] * np.sin(th)
        sp = np.hypot(u[:, k], v[:, k])
        pos = w > 0
        cuts = [0] + [i for i in range(1, t.size) if pos[i] != pos[i - 1]] + [t.size]
        fl, eb = [], []
        for a, b in zip(cuts[1:-2], cuts[2:-1], strict=True):  # complete half cycles
            seg = sp[a:b]
            m = seg.max()
            i = a + int(seg.argmax())
            if 0 < i < t.size - 1 and sp[i - 1] <= sp[i] > sp[i + 1]:
                y0, y1, y2 = sp[i - 1], sp[i], sp[i + 1]
                den = y0 - 2 * y1 + y2
                if den < 0:
                    m = max(m, y1 - 0.125 * (y0 - y2) ** 2 / den)
            (fl if pos[a] else eb).append(m)
        assert stats["flood"][k] == pytest.approx(np.mean(fl), rel=1e-6)
        assert stats["ebb"][k] == pytest.approx(np.mean(eb), rel=1e-6)
        assert stats["speed_std"][k] == pytest.approx(np.std(fl + eb), rel=1e-5, abs=1e-9)


def test_chunking_does_not_change_the_result():
    rng = np.random.default_rng(5)
    tu = xr.Dataset({c: xr.DataArray(rng.normal(size=(3, 3)) + 1j * rng.normal(size=(3, 3)),
                                     dims=("y", "x"), coords=COORDS, attrs={"units": "m^2/s"})
                     for c in ("m2", "s2", "k1", "o1")})
    tv = tu.map(lambda a: a * (0.3 - 0.5j))
    a = tides.tidal_fields(tu, tv, depth_field(), chunk_cells=2, workers=2)
    b = tides.tidal_fields(tu, tv, depth_field(), chunk_cells=10_000, workers=1)
    xr.testing.assert_allclose(a, b)


def test_land_is_nan_and_still_water_is_zero():
    u = field(20.0)
    u[0, 0] = 0.0
    tu, tv = xr.Dataset({"m2": u}), constants({"m2": 0.0})
    depth = depth_field()
    depth[2, 2] = np.nan
    out = tides.tidal_fields(tu, tv, depth, infer_minor=False)
    assert float(out["tidal_speed"][0, 0]) == 0.0
    assert np.isnan(out["tidal_speed"][2, 2]) and np.isnan(out["tidal_axis"][2, 2])
    assert np.isfinite(out["tidal_speed"][1, 1])
    for name in ("tidal_speed", "tidal_axis", "tidal_flood", "tidal_ebb"):
        assert out[name].attrs["units"] and "pyTMD" in out[name].attrs["provenance"]


def test_transports_in_other_units_are_converted():
    a = tides.tidal_fields(constants({"m2": 30.0}), constants({"m2": 0.0}), depth_field(),
                           infer_minor=False)
    b = tides.tidal_fields(constants({"m2": 30.0e4}, "cm^2/s"),
                           constants({"m2": 0.0}, "cm^2/s"), depth_field(), infer_minor=False)
    xr.testing.assert_allclose(a["tidal_speed"], b["tidal_speed"])


# ------------------------------------------------------------------ bad input
def test_negative_depth_is_an_error():
    with pytest.raises(InputError, match="negative") as err:
        tides.tidal_fields(constants({"m2": 1.0}), constants({"m2": 1.0}), depth_field(-10.0))
    assert err.value.variable == "depth"


def test_currents_instead_of_transports_is_an_error():
    with pytest.raises(InputError, match="transport"):
        tides.tidal_fields(constants({"m2": 1.0}, "cm/s"), constants({"m2": 1.0}, "cm/s"),
                           depth_field())


def test_mismatched_grid_and_constituents_are_errors():
    other = constants({"m2": 1.0}).assign_coords(x=X * 2, y=Y * 2)
    with pytest.raises(InputError, match="grid mismatch"):
        tides.tidal_fields(other, other, depth_field())
    with pytest.raises(InputError, match="different constituents"):
        tides.tidal_fields(constants({"m2": 1.0}), constants({"s2": 1.0}), depth_field())
    with pytest.raises(InputError, match="no tidal constituent"):
        tides.tidal_fields(xr.Dataset({"depth": field(1.0)}), constants({"m2": 1.0}),
                           depth_field())


# ------------------------------------------------------------------ from a model
def test_tidal_fields_from_model_interpolates_from_the_model_grid():
    # a CATS2008-like model grid (its own polar stereographic CRS, km) with uniform constants
    crs = dict(proj="stere", lat_0=-90, lat_ts=-71, lon_0=-70, x_0=0, y_0=0, datum="WGS84",
               units="km")
    xm = np.arange(-3000.0, 3001.0, 100.0)
    model_coords = {"y": xm, "x": xm}

    def model_ds(value):
        return xr.Dataset(
            {"m2": xr.DataArray(np.full((xm.size, xm.size), value, complex), dims=("y", "x"),
                                coords=model_coords, attrs={"units": "m^2/s"})},
            attrs={"crs": crs, "source": "synthetic CATS-like"})

    grid = xr.Dataset({"depth": depth_field(200.0)})
    out = tides.tidal_fields_from_model({"U": model_ds(40.0), "V": model_ds(0.0)}, grid,
                                        infer_minor=False)
    direct = tides.tidal_fields(constants({"m2": 40.0}), constants({"m2": 0.0}),
                                depth_field(200.0), infer_minor=False)
    xr.testing.assert_allclose(out["tidal_speed"], direct["tidal_speed"])
    xr.testing.assert_allclose(out["tidal_axis"], direct["tidal_axis"])
    assert out["tidal_speed"].values[0, 0] == pytest.approx(0.2 * mean_nodal_factor("m2"),
                                                            rel=2e-3)


def test_tidal_fields_from_model_needs_depth_and_transports():
    with pytest.raises(InputError, match="depth"):
        tides.tidal_fields_from_model((constants({"m2": 1.0}),) * 2, xr.Dataset(coords=COORDS))
    with pytest.raises(InputError, match="transports"):
        tides.tidal_fields_from_model(42, xr.Dataset({"depth": depth_field()}))


PROJ4_CATS = ("+proj=stere +lat_0=-90 +lat_ts=-71 +lon_0=-70 +k=1 +x_0=0 +y_0=0 +datum=WGS84 "
              "+units=m +no_defs")


def write_tmd3(path, u_m2):
    """A tiny CATS-like TMD3 NetCDF (the 2023 CATS2008 format) with uniform M2 transports."""
    x = np.arange(-3.0e6, 3.0001e6, 2.0e5)
    y = x[::-1].copy()
    shape = (2, y.size, x.size)
    ure = np.zeros(shape)
    ure[0] = u_m2
    dims = ("constituents", "y", "x")
    zero = np.zeros(shape)
    xr.Dataset({
        "URe": (dims, ure, {"units": "m^2/s"}), "UIm": (dims, zero, {"units": "m^2/s"}),
        "VRe": (dims, zero, {"units": "m^2/s"}), "VIm": (dims, zero, {"units": "m^2/s"}),
        "hRe": (dims, zero, {"units": "m"}), "hIm": (dims, zero, {"units": "m"}),
        "wct": (("y", "x"), np.full(shape[1:], 1000.0)),
        "mask": (("y", "x"), np.ones(shape[1:], "i1")),
        "constituents": (("constituents",), np.arange(2), {"constituent_order": "m2 s2"}),
        "mapping": ((), 0, {"spatial_proj4": PROJ4_CATS}),
    }, coords={"x": x, "y": y}).to_netcdf(path)


def tmd3_model(path):
    import pyTMD.io

    group = {"model_file": str(path), "units": "m^2/s"}
    return pyTMD.io.model().from_dict({
        "format": "TMD3", "name": "CATS-like test", "projection": PROJ4_CATS,
        "u": {**group, "variable": "zonal_tidal_current"},
        "v": {**group, "variable": "meridional_tidal_current"}})


def test_tidal_fields_from_a_pytmd_model_object(tmp_path):
    path = tmp_path / "cats_like_tmd3.nc"
    write_tmd3(path, 40.0)
    grid = xr.Dataset({"depth": depth_field(200.0)})
    out = tides.tidal_fields_from_model(tmd3_model(path), grid, infer_minor=False)
    # transports of the model divided by the grid's depth (200 m), not the model's (1000 m)
    expected = 40.0 / 200.0 * mean_nodal_factor("m2")
    assert np.allclose(out["tidal_speed"], expected, rtol=2e-3)
    # eastward U: the principal axis is east-west, i.e. the grid convergence (mod pi)
    xx, yy = np.meshgrid(X, Y)
    diff = 2.0 * (out["tidal_axis"].values - np.arctan2(-xx, yy))
    assert np.allclose(np.angle(np.exp(1j * diff)), 0.0, atol=1e-6)
    assert "TMD3" in out["tidal_speed"].attrs["provenance"]


def test_missing_model_files_are_an_input_error(tmp_path):
    grid = xr.Dataset({"depth": depth_field(200.0)})
    with pytest.raises(InputError, match="tide model files"):
        tides.tidal_fields_from_model(tmd3_model(tmp_path / "absent.nc"), grid)
