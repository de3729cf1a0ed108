"""Inverse dynamics of the crinoid arm (thesis Sec 4.4; SPEC §5)."""

from .inverse import (
    MOMENT_MODELS,
    JointLoads,
    added_mass,
    inverse_dynamics,
    joint_angular_velocity,
    moment_of_inertia,
    thesis_moment,
)

__all__ = [
    "MOMENT_MODELS",
    "JointLoads",
    "added_mass",
    "inverse_dynamics",
    "joint_angular_velocity",
    "moment_of_inertia",
    "thesis_moment",
]
