"""The TrajectoryPlanner LeafSystem: ordered waypoints in, Drake
PiecewisePolynomial position and yaw trajectories out.  It plans once per
distinct input (a cache entry that depends only on the waypoint port)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer
from pydrake.trajectories import PiecewisePolynomial

from acdc_drake.planning.config import PlannerConfig
from acdc_drake.planning.legs import PlannedTrajectory
from acdc_drake.planning.tour import plan_tour


class TrajectoryPlanner(LeafSystem):
    """Input `waypoints` (list[Waypoint]); outputs `position_trajectory`
    (3x1 PiecewisePolynomial, m), `yaw_trajectory` (1x1, rad),
    `camera_pitch_trajectory` (1x1, rad) and `plan` (the PlannedTrajectory
    with corridor, shots, timing and status).  With `tmap` None the map
    comes from input port `traversability_map`.  Optional input
    `keep_out_of_view` ((N, 3) points in excluded places) turns the camera
    away from them between shots."""

    def __init__(self, tmap, config: PlannerConfig | None = None):
        super().__init__()
        self._tmap = tmap
        self._config = config or PlannerConfig()
        self._waypoints_port = self.DeclareAbstractInputPort("waypoints", AbstractValue.Make([]))
        prerequisites = {self._waypoints_port.ticket()}
        if tmap is None:
            self._map_port = self.DeclareAbstractInputPort("traversability_map", AbstractValue.Make(object()))
            prerequisites.add(self._map_port.ticket())
        # Points inside places the shot list excludes ((N, 3), optional):
        # the transitions keep them out of the camera.
        self._keep_out_port = self.DeclareAbstractInputPort("keep_out_of_view", AbstractValue.Make(np.zeros((0, 3))))
        prerequisites.add(self._keep_out_port.ticket())
        self._plan_cache = self.DeclareCacheEntry(
            "plan",
            ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_plan),
            prerequisites,
        )
        ticket = {self._plan_cache.ticket()}
        self.DeclareAbstractOutputPort("position_trajectory", lambda: AbstractValue.Make(PiecewisePolynomial()),
                                       self._calc_position, prerequisites_of_calc=ticket)
        self.DeclareAbstractOutputPort("yaw_trajectory", lambda: AbstractValue.Make(PiecewisePolynomial()),
                                       self._calc_yaw, prerequisites_of_calc=ticket)
        self.DeclareAbstractOutputPort("plan", lambda: AbstractValue.Make(None), self._calc_planned,
                                       prerequisites_of_calc=ticket)
        # Camera (gimbal) pitch along the flight, rad: level unless a shot
        # asks otherwise (top_down, orbits of low subjects).
        self.DeclareAbstractOutputPort("camera_pitch_trajectory", lambda: AbstractValue.Make(PiecewisePolynomial()),
                                       self._calc_pitch, prerequisites_of_calc=ticket)

    def _calc_plan(self, context, value):
        waypoints = self._waypoints_port.Eval(context)
        tmap = self._tmap if self._tmap is not None else self._map_port.Eval(context)
        keep_out = self._keep_out_port.Eval(context) if self._keep_out_port.HasValue(context) else None
        value.set_value(plan_tour(list(waypoints), tmap, self._config, keep_out_of_view=keep_out))

    def _plan(self, context) -> PlannedTrajectory:
        return self._plan_cache.Eval(context)

    def _calc_position(self, context, output):
        output.set_value(self._plan(context).position_trajectory())

    def _calc_yaw(self, context, output):
        output.set_value(self._plan(context).yaw_trajectory())

    def _calc_pitch(self, context, output):
        output.set_value(self._plan(context).pitch_trajectory())

    def _calc_planned(self, context, output):
        output.set_value(self._plan(context))
