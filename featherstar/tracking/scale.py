"""Image scale: laser scale on a reference frame and arm-length regressions (Eq 4.21-4.23).

The lasers give the true scale only on a frame where they hit the organism (the reference
frame, e.g. #128 of RS620018, Fig 5.4). Every other frame is scaled so that each arm keeps the
length it has on the reference frame: the arm's length over the frames is fitted by a line
l(i) = a i + b (Fig 5.6) and frame i is multiplied by (Eq 4.22-4.23)

    scl_i = (a i_ref + b) / (a i + b).

The coefficients can be fitted here (:func:`fit_length_regression`), given directly, or taken
from the thesis's Tab A.1 (:func:`load_tab_a1`, shipped as
``featherstar/data/tab_a1_scale_coefficients.csv``). a and b are in whatever length unit the
lengths were measured in (only their ratio matters); i is the image number as used when the
regression was made (Tab A.1 counts images from 1).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import overload

import numpy as np

from .._typing import ArrayLike, FloatArray, PathLike
from ..errors import InputError

TAB_A1 = "tab_a1_scale_coefficients.csv"
#: Sample names printed differently in the thesis (Tab 4.1 vs Tab A.1).
SAMPLE_ALIASES = {"RS610012": "RS600012"}


@dataclass(frozen=True)
class LengthRegression:
    """Arm-length regression l(i) = a i + b of one arm (Eq 4.22, Tab A.1).

    Attributes
    ----------
    a : float
        Slope [length unit per image].
    b : float
        Intercept [length unit].
    ref_frame : int
        Reference image number.
    std : float
        Standard deviation of the lengths about the line [length unit] (NaN if unknown).
    arm, sample : str
        Identifiers.
    """

    a: float
    b: float
    ref_frame: int
    std: float = float("nan")
    arm: str = ""
    sample: str = ""

    def length(self, i: ArrayLike) -> FloatArray:
        """Regression length a i + b at image number(s) *i*."""
        return self.a * np.asarray(i, dtype=float) + self.b

    def factors(self, i: ArrayLike) -> FloatArray:
        """Scale factors scl_i = (a i_ref + b)/(a i + b) (Eq 4.22)."""
        den = self.length(i)
        if np.any(den <= 0):
            raise InputError(f"arm {self.arm!r}: regression length a*i + b is not positive over "
                             "the frames", variable="scale", fix="check a, b and the frame numbers")
        return self.length(self.ref_frame) / den


def laser_scale(distance_px: ArrayLike, separation_m: float = 0.04) -> FloatArray:
    """Metres per pixel f_scl = 0.04 m / n px (Eq 4.21)."""
    n = np.asarray(distance_px, dtype=float)
    if np.any(~(n > 0)):
        raise InputError("laser-dot distance must be positive", variable="laser")
    return separation_m / n


def fit_length_regression(frames: ArrayLike, lengths: ArrayLike, ref_frame: int, *, arm: str = "",
                          sample: str = "") -> LengthRegression:
    """Least-squares line through an arm's lengths over the frames (Fig 5.6).

    Parameters
    ----------
    frames : array_like (n,)
        Image numbers.
    lengths : array_like (n,)
        Arm lengths (any unit); NaN entries are ignored.
    ref_frame : int
        Reference image number.
    """
    i = np.asarray(frames, dtype=float)
    y = np.asarray(lengths, dtype=float)
    ok = np.isfinite(y)
    if ok.sum() < 2:
        raise InputError(f"arm {arm!r}: fewer than 2 frames with a length", variable="scale")
    a, b = np.polyfit(i[ok], y[ok], 1)
    resid = y[ok] - (a * i[ok] + b)
    std = float(np.std(resid, ddof=2)) if ok.sum() > 2 else float("nan")
    return LengthRegression(a=float(a), b=float(b), ref_frame=int(ref_frame), std=std, arm=arm,
                            sample=sample)


def polyline_length(xy: ArrayLike) -> FloatArray:
    """Length of each frame's point chain [same unit as xy], NaN padding ignored.

    Parameters
    ----------
    xy : array_like (n_frames, n_points, 2)
    """
    d = np.linalg.norm(np.diff(np.asarray(xy, float), axis=1), axis=-1)
    return np.nansum(d, axis=1)


def scale_factors(regressions: Mapping[str, LengthRegression], frames: ArrayLike
                  ) -> dict[str, FloatArray]:
    """Per-arm scale factors scl_i (Eq 4.22) on *frames*."""
    return {arm: reg.factors(frames) for arm, reg in regressions.items()}


def apply_scale(xy: ArrayLike, factors: ArrayLike) -> FloatArray:
    """SPL_i = SPL_i scl_i (Eq 4.23): scale each frame's points about the arm base (point 0)."""
    xy = np.asarray(xy, dtype=float)
    base = xy[:, :1, :]
    return base + (xy - base) * np.asarray(factors, float)[:, None, None]


@overload
def load_tab_a1(sample: None = None, path: PathLike | None = None
                ) -> dict[str, dict[str, LengthRegression]]: ...
@overload
def load_tab_a1(sample: str, path: PathLike | None = None) -> dict[str, LengthRegression]: ...
def load_tab_a1(sample: str | None = None, path: PathLike | None = None
                ) -> dict[str, dict[str, LengthRegression]] | dict[str, LengthRegression]:
    """Tab A.1 regressions, keyed by sample then arm (or by arm for one *sample*).

    Parameters
    ----------
    sample : str, optional
        RS600012 (alias RS610012), RS619007, RS620008 or RS620018.
    path : str or Path, optional
        Another table with the same columns (sample, arm, ref_frame, a, b, std).
    """
    import pandas as pd

    if path is None:
        with resources.as_file(resources.files("featherstar") / "data" / TAB_A1) as p:
            df = pd.read_csv(p, comment="#")
        src = TAB_A1
    else:
        path = Path(path)
        if not path.is_file():
            raise InputError("scale table not found", source=path)
        df = pd.read_csv(path, comment="#")
        src = str(path)
    need = {"sample", "arm", "ref_frame", "a", "b"}
    if need - set(df.columns):
        raise InputError(f"scale table needs columns {', '.join(sorted(need))}", source=src)
    table: dict = {}
    for row in df.itertuples(index=False):
        reg = LengthRegression(a=float(row.a), b=float(row.b), ref_frame=int(row.ref_frame),
                               std=float(getattr(row, "std", np.nan)), arm=str(row.arm),
                               sample=str(row.sample))
        table.setdefault(reg.sample, {})[reg.arm] = reg
    if sample is None:
        return table
    key = SAMPLE_ALIASES.get(sample, sample)
    if key not in table:
        raise InputError(f"no sample {sample!r} in the scale table (samples: "
                         f"{', '.join(table)})", source=src, variable="scale.sample")
    return table[key]
