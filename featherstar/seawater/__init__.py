"""Fluid properties of seawater: density and viscosity (thesis Sec 4.3.1, Tab B.1-B.4, Tab 5.6).

Two methods (SPEC §1):

* ``"kuder2011"`` (default) - seawater as an NaCl solution, as in the thesis: Rowe & Chou
  (1970) density and Kuder's (2011) viscosity (Laliberte NaCl + IAPWS-85 water, log-mixed).
  Reproduces Tab 5.6 to every printed digit.
* ``"teos10"`` - TEOS-10 density from ``gsw`` and the seawater viscosity of Sharqawy,
  Lienhard & Zubair (2010).

>>> props = seawater_properties(-1.84, 2.70, 0.0344)
>>> round(props.density, 2), f"{props.dynamic_viscosity:.3e}"
(1026.66, '1.860e-03')
"""

from .kuder2011 import (
    iapws85_water_viscosity,
    kuder2011_density,
    kuder2011_specific_volume,
    kuder2011_viscosity,
    laliberte_nacl_viscosity,
)
from .properties import METHODS, SeawaterProperties, seawater_properties
from .teos10 import sharqawy2010_viscosity, sharqawy2010_water_viscosity, teos10_density

__all__ = [
    "METHODS",
    "SeawaterProperties",
    "iapws85_water_viscosity",
    "kuder2011_density",
    "kuder2011_specific_volume",
    "kuder2011_viscosity",
    "laliberte_nacl_viscosity",
    "seawater_properties",
    "sharqawy2010_viscosity",
    "sharqawy2010_water_viscosity",
    "teos10_density",
]
