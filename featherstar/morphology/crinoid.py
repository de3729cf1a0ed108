"""The virtual crinoid: segment geometry, volume, mass and weight in water (thesis Sec 4.1, 5.1).

All arrays are in SI units (metres, m3, kg, N).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._typing import ArrayLike, FloatArray
from ..errors import InputError
from ..units import GRAVITY
from .species import Species, load_species

if TYPE_CHECKING:  # virtual_crinoid imports the seawater package only when it runs
    from ..seawater import SeawaterProperties


def brachial_dimensions(species: Species, arm_length: float) -> tuple[FloatArray, FloatArray]:
    """Lengths and diameters of the brachials of one arm (Eq 5.1; SPEC §2).

    The number of brachials is the number of whole Eq 5.1 brachials that fit into the arm
    (cumulative length <= arm length; 79 for the 0.140 m mean model, as Tab 5.1); the tip
    left over (shorter than one distal brachial) is not modelled.

    Parameters
    ----------
    species : Species
        Regressions (mm over the position n_B = 1, 2, ... from the arm base).
    arm_length : float
        Arm length [m].

    Returns
    -------
    length, diameter : ndarray, shape (n_brachials,)
        Brachial cylinder length and diameter [m].
    """
    if not np.isfinite(arm_length) or arm_length <= 0:
        raise InputError(f"arm length must be positive, got {arm_length}", variable="arm_length")
    n_max = 100
    while True:
        n = np.arange(1, n_max + 1)
        length = np.asarray(species.brachial_length(n), dtype=float) * 1e-3
        if np.any(length <= 0):
            raise InputError("brachial length regression becomes non-positive before the arm "
                             f"length {arm_length} m is reached", source=species.source,
                             variable="brachial.length")
        total = np.cumsum(length)
        if total[-1] >= arm_length:
            break
        n_max *= 2
    count = int(np.searchsorted(total, arm_length * (1 + 1e-12), side="right"))
    if count < 2:
        raise InputError(f"arm length {arm_length} m holds fewer than 2 brachials",
                         variable="arm_length")
    n = n[:count]
    diameter = np.asarray(species.brachial_diameter(n), dtype=float) * 1e-3
    if np.any(diameter <= 0):
        raise InputError("brachial diameter regression is non-positive along the arm",
                         source=species.source, variable="brachial.diameter")
    return length[:count], diameter


def cylinder_volume(length: ArrayLike, diameter: ArrayLike) -> FloatArray:
    """Volume of a cylinder, ``pi / 4 d^2 l``.

    Parameters
    ----------
    length, diameter : array_like
        Length and diameter [m] (broadcast together).

    Returns
    -------
    ndarray
        Volume [m3].
    """
    return np.pi / 4.0 * np.asarray(diameter) ** 2 * np.asarray(length)


@dataclass(frozen=True)
class VirtualCrinoid:
    """Geometry and masses of a virtual feather star (one arm is modelled, ``arms`` copies).

    Attributes
    ----------
    brachial_length, brachial_diameter : ndarray (n,)
        Brachial cylinders [m] (Eq 5.1).
    pinnular_length : ndarray (n_p,)
        Pinnular cylinder lengths [m] (Eq 5.2), the same on every pinnule.
    pinnular_diameter : ndarray (n, n_p)
        Pinnular diameters [m]: Eq 5.2 ratio times the diameter of the brachial it sits on.
    fused_diameter : ndarray (n,)
        Diameter [m] of the recovery-pose cylinder: brachial length, brachial plus its pinnules'
        volume (mass-preserving, SPEC §2).
    pinnule_angle : float
        Unfolded pinnule angle to the arm axis [rad].
    pinnules_per_brachial : int
        0 for an arm without pinnules.
    cirral_length, cirral_diameter : ndarray (n_c,)
        Cirral cylinders [m] (Eq 5.3 scaled to one cirrus of ``cirrus_length``).
    water_density : float
        Ambient seawater density [kg m-3].
    organism_density : float
        Tissue density [kg m-3] = water density + density excess.
    """

    species: Species
    arm_length: float
    arms: int
    brachial_length: np.ndarray
    brachial_diameter: np.ndarray
    pinnular_length: np.ndarray
    pinnular_diameter: np.ndarray
    fused_diameter: np.ndarray
    pinnule_angle: float
    pinnules_per_brachial: int
    calyx_diameter: float
    primibrachials: int
    primibrachial_length: float
    primibrachial_diameter: float
    cirri: int
    cirral_length: np.ndarray
    cirral_diameter: np.ndarray
    cirri_angle: float
    water_density: float
    dynamic_viscosity: float
    kinematic_viscosity: float
    density_excess: float

    # -- volumes [m3] ------------------------------------------------------------------------
    @property
    def n_brachials(self) -> int:
        """Number of brachials of one arm (79 for the mean model, Tab 5.1)."""
        return int(self.brachial_length.size)

    @property
    def brachial_volume(self) -> np.ndarray:
        """Volume of each brachial [m3]."""
        return cylinder_volume(self.brachial_length, self.brachial_diameter)

    @property
    def pinnular_volume(self) -> np.ndarray:
        """Volume of each pinnular of one pinnule [m3], shape (n, n_p)."""
        return cylinder_volume(self.pinnular_length[None, :], self.pinnular_diameter)

    @property
    def pinnule_volume(self) -> np.ndarray:
        """Volume of all pinnules of each brachial [m3], shape (n,)."""
        return self.pinnules_per_brachial * self.pinnular_volume.sum(axis=1)

    @property
    def segment_volume(self) -> np.ndarray:
        """Brachial plus its pinnules [m3] (= fused cylinder volume), shape (n,)."""
        return self.brachial_volume + self.pinnule_volume

    @property
    def arm_volume(self) -> float:
        """Volume of one arm, brachials plus pinnules [m3]."""
        return float(self.segment_volume.sum())

    @property
    def cirri_volume(self) -> float:
        """Volume of all cirri [m3]."""
        return float(self.cirri * cylinder_volume(self.cirral_length, self.cirral_diameter).sum())

    @property
    def calyx_volume(self) -> float:
        """Volume of the calyx, a sphere of ``calyx_diameter`` [m3]."""
        return float(np.pi / 6.0 * self.calyx_diameter**3)

    @property
    def primibrachial_volume(self) -> float:
        """Volume of all primibrachials [m3]."""
        return float(self.primibrachials * cylinder_volume(self.primibrachial_length,
                                                           self.primibrachial_diameter))

    @property
    def volume(self) -> float:
        """Whole-organism volume [m3] (Eq 4.61 sum)."""
        return (self.arms * self.arm_volume + self.cirri_volume + self.calyx_volume
                + self.primibrachial_volume)

    # -- masses -------------------------------------------------------------------------------
    @property
    def organism_density(self) -> float:
        """Tissue density [kg m-3] = water density + density excess."""
        return self.water_density + self.density_excess

    @property
    def mass_in_air(self) -> float:
        """Wet mass [kg] = V (rho_sw + density excess) (Eq 4.6-4.7, SPEC §2)."""
        return self.volume * self.organism_density

    @property
    def mass_in_water(self) -> float:
        """Mass in water [kg] = V * density excess (Eq 4.4)."""
        return self.volume * self.density_excess

    @property
    def weight_in_water(self) -> float:
        """Weight in water [N] (WIW * g)."""
        return self.mass_in_water * GRAVITY

    def summary(self) -> dict:
        """Reporting-unit summary (cm3, g, mN) as in Tab 5.1.

        Returns
        -------
        dict
            Species name, arm length, counts of arms, brachials, pinnulars, cirri and
            cirrals, pinnule length and angle, calyx diameter, volumes, masses, the weight in
            water and the densities of water and tissue (the unit is in each key).
        """
        return {
            "species": self.species.name,
            "arm_length_m": self.arm_length,
            "arms": self.arms,
            "n_brachials": self.n_brachials,
            "n_pinnulars": int(self.pinnular_length.size) if self.pinnules_per_brachial else 0,
            "pinnule_length_m": float(self.pinnular_length.sum()) if self.pinnules_per_brachial
            else 0.0,
            "pinnule_angle_deg": float(np.degrees(self.pinnule_angle)),
            "n_cirri": self.cirri,
            "n_cirrals": int(self.cirral_length.size),
            "calyx_diameter_mm": self.calyx_diameter * 1e3,
            "volume_cm3": self.volume * 1e6,
            "arm_volume_cm3": self.arm_volume * 1e6,
            "mass_g": self.mass_in_air * 1e3,
            "weight_in_water_g": self.mass_in_water * 1e3,
            "weight_in_water_mN": self.weight_in_water * 1e3,
            "water_density_kg_m3": self.water_density,
            "organism_density_kg_m3": self.organism_density,
        }


def virtual_crinoid(
    species: Species | str | None = None,
    *,
    arm_length: float | None = None,
    arms: int | None = None,
    pinnule_angle: float | None = None,
    pinnules: bool = True,
    density_excess: float | None = None,
    cirri_angle: float | None = None,
    water: SeawaterProperties | None = None,
) -> VirtualCrinoid:
    """Build the virtual crinoid from a species' regressions (thesis Sec 4.1; SPEC §2).

    Parameters
    ----------
    species : Species or str, optional
        Species preset or TOML path (default *P. kerguelensis*).
    arm_length : float, optional
        Arm length [m]; default the species' value (0.140 m).
    arms : int, optional
        Number of arms (default 12).
    pinnule_angle : float, optional
        Unfolded pinnule angle to the arm axis [deg] (default 67.1).
    pinnules : bool
        False builds an arm of bare brachials (Tab 5.5 "without").
    density_excess : float, optional
        Tissue density over seawater [kg m-3] (default 56).
    cirri_angle : float, optional
        Angle between cirri and the oral-aboral axis [deg] (default 45).
    water : SeawaterProperties, optional
        Ambient water; default computed from the species' temperature, pressure and salinity.

    Returns
    -------
    VirtualCrinoid
        Segment geometry of one arm (brachials, pinnulars), the calyx, cirri and
        primibrachials, the masses and the water properties.
    """
    from ..seawater import seawater_properties
    from ..validation import check_number

    if arm_length is not None:
        arm_length = check_number(arm_length, "arm_length", low=0.0, low_open=True, high=1.0,
                                  unit="m", fix="give the arm length in metres, e.g. 0.14")
    if arms is not None:
        arms = int(check_number(arms, "arms", low=1, high=200, integer=True))
    if pinnule_angle is not None:
        pinnule_angle = check_number(pinnule_angle, "pinnule_angle", low=0.0, high=90.0,
                                     unit="deg")
    if density_excess is not None:
        density_excess = check_number(density_excess, "density_excess", low=0.0, high=2000.0,
                                      unit="kg m-3", fix="give the tissue density over "
                                      "seawater in kg m-3, e.g. 56")
    if cirri_angle is not None:
        cirri_angle = check_number(cirri_angle, "cirri_angle", low=0.0, high=90.0, unit="deg")
    sp = species if isinstance(species, Species) else load_species(species)
    if water is None:
        w = sp.water
        water = seawater_properties(w.temperature, w.pressure, w.salinity, method=w.method)
    L = sp.arm_length if arm_length is None else float(arm_length)
    length, diameter = brachial_dimensions(sp, L)
    n_p = np.arange(1, sp.pinnulars + 1)
    p_len = np.asarray(sp.pinnular_length(n_p), dtype=float) * 1e-3
    if np.any(p_len <= 0):
        raise InputError("pinnular length regression is non-positive", source=sp.source,
                         variable="pinnule.length")
    p_dia = np.asarray(sp.pinnular_diameter_ratio(n_p), dtype=float)[None, :] * diameter[:, None]
    per = sp.pinnules_per_brachial if pinnules else 0
    pin_vol = per * cylinder_volume(p_len[None, :], p_dia).sum(axis=1)
    fused = np.sqrt(4.0 * (cylinder_volume(length, diameter) + pin_vol) / (np.pi * length))
    n_c = np.arange(1, sp.cirrals + 1)
    c_len = np.asarray(sp.cirral_length(n_c), dtype=float) * 1e-3
    c_len = c_len * (sp.cirrus_length / c_len.sum())  # shape scaled in length (SPEC §2)
    c_dia = np.asarray(sp.cirral_diameter(n_c), dtype=float) * 1e-3
    angle = sp.pinnule_angle if pinnule_angle is None else float(pinnule_angle)
    if not 0.0 <= angle <= 90.0:
        raise InputError(f"pinnule angle {angle} deg outside 0...90", variable="pinnule_angle")
    n_arms = sp.arms if arms is None else int(arms)
    if n_arms < 1:
        raise InputError("at least one arm", variable="arms")
    return VirtualCrinoid(
        species=sp,
        arm_length=L,
        arms=n_arms,
        brachial_length=length,
        brachial_diameter=diameter,
        pinnular_length=p_len,
        pinnular_diameter=p_dia,
        fused_diameter=fused,
        pinnule_angle=float(np.radians(angle)),
        pinnules_per_brachial=per,
        calyx_diameter=sp.calyx_diameter,
        primibrachials=sp.primibrachials,
        primibrachial_length=sp.primibrachial_length,
        primibrachial_diameter=sp.primibrachial_diameter,
        cirri=sp.cirri,
        cirral_length=c_len,
        cirral_diameter=c_dia,
        cirri_angle=float(np.radians(sp.cirri_angle if cirri_angle is None else cirri_angle)),
        water_density=float(water.density),
        dynamic_viscosity=float(water.dynamic_viscosity),
        kinematic_viscosity=float(water.kinematic_viscosity),
        density_excess=sp.density_excess if density_excess is None else float(density_excess),
    )
