"""Arm kinematics from tracked points (thesis Sec 4.2; SPEC §3)."""

from .derivatives import (
    circular_angle_average,
    circular_angular_rate,
    circular_central_difference,
    circular_moving_average,
    wrap_angle,
)
from .model import (
    ArmKinematics,
    arm_kinematics,
    kinematics_from_angles,
    kinematics_from_positions,
    mean_arm_length,
    positions_from_angles,
)
from .points import MIN_FRAMES, TrackedArm, TrackedPoints, format_tracks, read_tracks, write_tracks
from .spline import ArmSplines, fit_arm_splines, segment_angles, slice_arm

__all__ = [
    "MIN_FRAMES",
    "ArmKinematics",
    "ArmSplines",
    "TrackedArm",
    "TrackedPoints",
    "arm_kinematics",
    "circular_angle_average",
    "circular_angular_rate",
    "circular_central_difference",
    "circular_moving_average",
    "fit_arm_splines",
    "format_tracks",
    "kinematics_from_angles",
    "kinematics_from_positions",
    "mean_arm_length",
    "positions_from_angles",
    "read_tracks",
    "segment_angles",
    "slice_arm",
    "wrap_angle",
    "write_tracks",
]
