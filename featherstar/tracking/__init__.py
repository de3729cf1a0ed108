"""From ROV video to arm kinematics (thesis Sec 4.2, 4.2.1, 4.2.2, 4.3.9; Tab 5.3, Tab A.1).

Modules
-------
video
    Frames from video with the ffmpeg bundled in imageio-ffmpeg.
deeplabcut
    DeepLabCut CSV/HDF5 and featherstar image-points CSV readers, likelihood filtering.
camera
    Thesis rectification (Eq 4.8-4.16, 4.21) and exact pinhole back-projection; deviation map.
orientation
    Heading and body frame (Eq 4.17-4.20).
scale
    Laser scale and arm-length regressions (Eq 4.21-4.23, Tab A.1).
swimtrack
    Swim track (body minus reference) and Tab 5.3 vertical speed.
cycles
    Cutting, time normalisation, synchronisation and averaging of stroke cycles (Eq 4.30-4.35).
pipeline
    The ``track process`` step and its TOML configuration.
synthetic
    Synthetic footage with known truth.
"""

from .camera import (
    Camera,
    RectificationDeviation,
    back_project,
    camera_from_dict,
    plane_distance,
    project,
    rectification_deviation,
    rectify,
    thesis_rectify,
    thesis_scale,
)
from .cycles import (
    Cycle,
    CycleAverage,
    average_angles,
    average_cycles,
    cut_cycles,
    cycles_from_arm,
    power_stroke_start,
    resample_cycle,
)
from .deeplabcut import (
    DropReport,
    ImagePoints,
    Labels,
    filter_likelihood,
    read_deeplabcut,
    read_image_points,
    read_points_file,
    split_labels,
)
from .orientation import arm_body_frame, heading, oblique_correction, to_body_frame
from .pipeline import ProcessResult, TrackConfig, load_config, process_points, write_result
from .scale import (
    LengthRegression,
    apply_scale,
    fit_length_regression,
    laser_scale,
    load_tab_a1,
)
from .swimtrack import SwimTrack, VerticalSpeed, swim_track, vertical_speed
from .video import FrameSequence, VideoInfo, extract_frames, probe_video

__all__ = [
    "Camera", "Cycle", "CycleAverage", "DropReport", "FrameSequence", "ImagePoints", "Labels",
    "LengthRegression", "ProcessResult", "RectificationDeviation", "SwimTrack", "TrackConfig",
    "VerticalSpeed", "VideoInfo", "apply_scale", "arm_body_frame", "average_angles",
    "average_cycles", "back_project", "camera_from_dict", "cut_cycles", "cycles_from_arm",
    "extract_frames", "filter_likelihood", "fit_length_regression", "heading", "laser_scale",
    "load_config", "load_tab_a1", "oblique_correction", "plane_distance", "power_stroke_start",
    "probe_video", "process_points", "project", "read_deeplabcut", "read_image_points",
    "read_points_file", "rectification_deviation", "rectify", "resample_cycle", "split_labels",
    "swim_track", "thesis_rectify", "thesis_scale", "to_body_frame", "vertical_speed",
    "write_result",
]
