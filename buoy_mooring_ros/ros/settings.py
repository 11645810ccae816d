"""
The node's own settings: pacing, publishing and frame ids (docs/interface.md, "Parameters").

They are parameters of the same file as the system and are checked with it
(:func:`buoy_mooring_ros.interface.parameters.from_params`), but they are not part of the system
that the model simulates, so the model's :class:`~buoy_mooring_ros.model.system.SystemConfig`
does not carry them: :func:`node_settings` reads them from its flat parameters.
"""

from dataclasses import dataclass, fields

from buoy_mooring_ros.interface import parameters
from buoy_mooring_ros.model.system import SystemConfig


@dataclass(frozen=True)
class NodeSettings:
    """The node's loop and outputs (the parameters of the same names)."""

    real_time_factor: float    # simulated s per wall s; 0: as fast as possible
    publish_rate: float        # Hz, the publish tick
    publish_clock: bool        # stamps in simulated time, published on /clock
    publish_tf: bool           # /tf: world -> buoy
    publish_tf_static: bool    # /tf_static: world -> anchors
    world_frame: str           # frame id of the world frame N
    buoy_frame: str            # frame id of the buoy frame B


def node_settings(system: SystemConfig) -> NodeSettings:
    """Return the node's settings among ``system``'s parameters (defaults where unset)."""
    return NodeSettings(**{field.name: parameters.parameter(system.params, field.name)
                           for field in fields(NodeSettings)})
