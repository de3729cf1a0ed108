"""Blade-element hydrodynamics of a swimming crinoid (thesis Sec 4.3; SPEC §4)."""

from .arm import (
    ArmForces,
    HydroOptions,
    ReynoldsStatistics,
    arm_forces,
    pinnule_pose,
    relative_velocity,
    reynolds_statistics,
)
from .body import body_drag, calyx_drag, cirri_drag, primibrachial_drag
from .drag import (
    RE_LAMINAR_MAX,
    cylinder_axial_force,
    cylinder_cross_flow_drag_coefficient,
    cylinder_cross_flow_force,
    flat_plate_drag_coefficient,
    kummel_drag_coefficient,
    lamb_drag_coefficient,
    reynolds_number,
    stokes_sphere_drag,
)

__all__ = [
    "RE_LAMINAR_MAX",
    "ArmForces",
    "HydroOptions",
    "ReynoldsStatistics",
    "arm_forces",
    "body_drag",
    "calyx_drag",
    "cirri_drag",
    "cylinder_axial_force",
    "cylinder_cross_flow_drag_coefficient",
    "cylinder_cross_flow_force",
    "flat_plate_drag_coefficient",
    "kummel_drag_coefficient",
    "lamb_drag_coefficient",
    "pinnule_pose",
    "primibrachial_drag",
    "relative_velocity",
    "reynolds_number",
    "reynolds_statistics",
    "stokes_sphere_drag",
]
