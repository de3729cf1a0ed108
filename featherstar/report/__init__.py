"""Reports: figures of the thesis results."""

from .dispersal_maps import plot_arrival_map, plot_habitat_map, plot_scenario_panel
from .environment_compare import (
    environment_comparison_markdown,
    plot_comparison,
    write_comparison,
)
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
    "environment_comparison_markdown",
    "locomotion_figures",
    "plot_arrival_map",
    "plot_arm_poses",
    "plot_comparison",
    "plot_cost_of_transport",
    "plot_habitat_map",
    "plot_joint_loads",
    "plot_pinnule_state",
    "plot_scenario_panel",
    "plot_thrust_distribution",
    "plot_velocity_maps",
    "write_comparison",
]
