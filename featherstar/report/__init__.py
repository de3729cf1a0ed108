"""Reports: figures of the thesis results."""

from .dispersal_maps import plot_arrival_map, plot_habitat_map, plot_scenario_panel
from .figures import (
    locomotion_figures,
    plot_arm_poses,
    plot_cost_of_transport,
    plot_joint_loads,
    plot_pinnule_state,
    plot_thrust_distribution,
    plot_velocity_maps,
)

__all__ = [
    "locomotion_figures",
    "plot_arrival_map",
    "plot_arm_poses",
    "plot_cost_of_transport",
    "plot_habitat_map",
    "plot_joint_loads",
    "plot_pinnule_state",
    "plot_scenario_panel",
    "plot_thrust_distribution",
    "plot_velocity_maps",
]
