"""The waypoints that pass between stages.

`InitialWaypoint` is a camera pose with the description it should show (the
director's output, refinement's input); `RefinedWaypoint` is one after
refinement; `Waypoint` is the planner's input, a place to pass with the
heading there and the shot filmed there.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.math import RigidTransform

from acdc_drake.core.camera import camera_pose


@dataclass
class InitialWaypoint:
    """A posed waypoint with the description it should show."""

    description: str
    x: float
    y: float
    z: float
    yaw: float  # rad, heading of the optical axis (camera.py convention)
    pitch: float = 0.0
    roll: float = 0.0
    name: str = ""
    # The shot list's type for this waypoint ("establishing", "close",
    # "top_down", ...); empty: the oracle's default shot type.
    shot_type: str = ""
    # The retrieval's other candidate poses for this waypoint, as
    # (x, y, z, yaw) tuples: refinement duels them against this pose first.
    alternatives: list = field(default_factory=list, repr=False)

    def X_WC(self) -> RigidTransform:
        return camera_pose(self.x, self.y, self.z, self.yaw, self.pitch, self.roll)


@dataclass
class RefinedWaypoint(InitialWaypoint):
    """The refined pose plus where it started and how the duels went."""

    initial: InitialWaypoint | None = None
    comparisons: int = 0
    challenger_wins: int = 0
    renders: int = 0
    incumbents: list = field(default_factory=list, repr=False)  # pose rows per iteration
    stop_reason: str = ""  # why refinement stopped (RefinementTrace.stop_reason)
    wall_s: float = 0.0  # refinement time of this waypoint
    # Where the refined view shows its subject, [u, v] as fractions of the
    # width and height from the top left (refinement.grounding); None: at
    # the view's centre.  The planner places a moving shot's subject there.
    subject_bearing: list | None = None


@dataclass
class Waypoint:
    """A place the drone must pass, with the camera heading there.

    `yaw` (rad) is the heading of the body x axis (Drake camera convention:
    yaw = 0 looks along world +x).  `tolerance_m` > 0 lets the trajectory
    pass anywhere within that distance of `position`; 0 means exactly
    through it; None takes the planner's default.
    """

    position: np.ndarray
    yaw: float = 0.0
    description: str = ""
    tolerance_m: float | None = None
    extra: dict = field(default_factory=dict)
    # The shot filmed here (planning.shots.ShotPlan), None: pass through.
    shot: object = None

    def __post_init__(self):
        self.position = np.asarray(self.position, dtype=float).reshape(3)
        self.yaw = float(self.yaw)
