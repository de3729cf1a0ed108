r"""Tidal currents on the polar-stereographic grid (thesis Sec 4.7.3, 4.8.1, Figs 5.33-5.34).

Modules: :mod:`.harmonics` (constants, excursion, times, pyTMD basis, bounded depth),
:mod:`.statistics` (principal axis, half-cycle maxima), :mod:`.fields` (prediction on the grid)
and :mod:`.model` (from a tide model such as CATS2008).

The thesis predicts tidal currents from the circum-Antarctic CATS2008 model (Padman et al. 2002,
2008; an OTIS inverse model, Egbert & Erofeeva 2002) hourly over 28 days (1-28 January 2018)
at every grid cell, dividing the model's depth-integrated transports by the grid's own depth
(Eq 4.96-4.97; here bounded below by h_min = 10 m, SPEC §8, :func:`bounded_depth`), and keeps
per cell the mean of the flood maxima and of the ebb maxima (Fig 5.34) and the direction of the
flow (Fig 5.33). SPEC §8 settles the method.

Method
------
Harmonic prediction is linear in the complex constants ``hc``: for each constituent ``k``
``u(t) = f_k(t) [Re(hc_k) cos(theta_k(t)) - Im(hc_k) sin(theta_k(t))]`` with the nodal
corrections ``f``, ``u`` and phase ``theta`` of pyTMD (Sutterley et al., pyTMD). So the
prediction at many cells is one matrix product ``B @ C``: the basis ``B`` (time, 2K) is the
output of pyTMD's own :func:`pyTMD.predict.time_series` (and :func:`pyTMD.predict.infer_minor`)
for unit constants ``hc_k = 1`` and ``hc_k = 1j``; ``C`` (2K, cells) holds ``Re`` and ``Im`` of
the cells' constants. This reproduces pyTMD's prediction to rounding error (tested) and runs as
array operations over (time, cells), chunked over cells.

Conventions
-----------
* Constants are ``xarray.Dataset``\\ s in pyTMD's layout: one complex variable per constituent
  (``m2``, ``s2``, ...) with dims ``(y, x)``; ``units`` ``m^2/s`` (transport; converted with
  pint when different). ``U`` and ``V`` are eastward and northward (the TMD3 file convention,
  also for the polar-stereographic CATS2008). They are rotated to grid axes by the grid
  convergence before prediction.
* Principal axis: the major axis of the velocity covariance over the window,
  ``0.5 * atan2(2 cov(u_x, u_y), var(u_x) - var(u_y))``, in radians counter-clockwise from grid
  +x, in [-pi/2, pi/2). *Flood* is the flow with a positive component along that direction,
  *ebb* the flow towards the opposite one (the axis carries no coastal meaning).
* A half cycle is a maximal run of samples with the same sign of the along-axis component; its
  maximum is the largest current speed in it (refined by a parabola through the three samples
  around the peak). Half cycles cut by the start or end of the window are dropped.
  ``tidal_speed`` is the mean of the mean flood maximum and the mean ebb maximum (Sec 4.7.3:
  "the average of the incoming and outgoing maxima").

References
----------
Egbert, G. D. & Erofeeva, S. Y. (2002). Efficient inverse modeling of barotropic ocean tides.
J. Atmos. Oceanic Technol. 19, 183-204 (OTIS, harmonic constants and nodal corrections).
Padman, L., Fricker, H. A., Coleman, R., Howard, S. & Erofeeva, L. (2002). A new tide model for
the Antarctic ice shelves and seas. Ann. Glaciol. 34, 247-254; Padman, L., Erofeeva, S. Y. &
Fricker, H. A. (2008). Improving Antarctic tide models by assimilation of ICESat laser
altimetry over ice shelves. Geophys. Res. Lett. 35, L22504 (CATS2008).
Howard, S. L., Erofeeva, S. & Padman, L. (2019). CATS2008: Circum-Antarctic Tidal Simulation
version 2008. U.S. Antarctic Program Data Center, doi:10.15784/601235.
Sutterley, T. C. et al. pyTMD: Python-based tidal prediction software,
doi:10.5281/zenodo.5555395 (prediction, nodal corrections, minor-constituent inference).
Greene, C. A. et al. (2024). Tide Model Driver 3.0 (TMD3 file format: U, V are eastward and
northward transports in m^2 s-1, also for polar-stereographic models).
"""

from __future__ import annotations

from .fields import (
    predict_tidal_currents,
    tidal_fields,
)
from .harmonics import (
    C_SEMIDIURNAL,
    CHUNK_CELLS,
    MIN_TIDAL_DEPTH,
    THESIS_CONSTITUENTS,
    THESIS_DAYS,
    THESIS_START,
    TIDE_EPOCH,
    bounded_depth,
    harmonic_basis,
    prediction_times,
    tidal_excursion,
    tide_time,
    transports_to_velocity,
)
from .model import (
    tidal_fields_from_model,
)
from .statistics import (
    half_cycle_maxima,
    principal_axis,
    tidal_statistics,
)

__all__ = [
    "CHUNK_CELLS",
    "C_SEMIDIURNAL",
    "MIN_TIDAL_DEPTH",
    "THESIS_CONSTITUENTS",
    "THESIS_DAYS",
    "THESIS_START",
    "TIDE_EPOCH",
    "bounded_depth",
    "half_cycle_maxima",
    "harmonic_basis",
    "predict_tidal_currents",
    "prediction_times",
    "principal_axis",
    "tidal_excursion",
    "tidal_fields",
    "tidal_fields_from_model",
    "tidal_statistics",
    "tide_time",
    "transports_to_velocity",
]
