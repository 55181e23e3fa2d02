"""The planner's input: ordered, posed waypoints."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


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
