"""The quadrotor as a Drake LeafSystem (continuous state, see `dynamics`)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.common.eigen_geometry import Quaternion
from pydrake.systems.framework import BasicVector, LeafSystem

from acdc_drake.control.dynamics import NX, Q, QuadrotorModel
from acdc_drake.control.vehicle import VehicleParams


class QuadrotorPlant(LeafSystem):
    """Rigid-body quadrotor with first-order rotor dynamics.

    Input ports: `rotor_thrust_command` (4, N; clamped to the rotor limits),
    `wind_velocity` (3, m/s in world; optional, zero if unconnected).
    Output ports: `state` (17: p, q, v, w_B, T), `pose` (RigidTransform X_WB).
    """

    def __init__(self, vehicle: VehicleParams, thrust_map_gain=None):
        super().__init__()
        self.vehicle = vehicle
        self.model = QuadrotorModel(vehicle)
        # A per-rotor thrust-map error: the rotor produces gain * its nominal
        # thrust for the same command (the hardware rig uses this).
        self.thrust_map_gain = np.ones(4) if thrust_map_gain is None else np.asarray(thrust_map_gain, float)
        # Thrust limits hold for the rotor's real (scaled) output.
        self.model.t_min = vehicle.rotor_thrust_min_n * self.thrust_map_gain
        self.model.t_max = vehicle.rotor_thrust_max_n * self.thrust_map_gain
        self.command_port = self.DeclareVectorInputPort("rotor_thrust_command", 4)
        self.wind_port = self.DeclareVectorInputPort("wind_velocity", 3)
        x0 = np.zeros(NX)
        x0[3] = 1.0
        self.state_index = self.DeclareContinuousState(BasicVector(x0), 3, 3, NX - 6)
        self.DeclareVectorOutputPort("state", NX, self._calc_state, {self.all_state_ticket()})
        self.DeclareAbstractOutputPort(
            "pose", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose, {self.all_state_ticket()}
        )

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = context.get_continuous_state_vector().CopyToVector()
        u = self.command_port.Eval(context) * self.thrust_map_gain
        wind = self.wind_port.Eval(context) if self.wind_port.HasValue(context) else None
        xdot = self.model.derivatives(x, u, wind_W=wind, quaternion_stabilisation=10.0)
        derivatives.get_mutable_vector().SetFromVector(xdot)

    def _calc_state(self, context, output):
        output.SetFromVector(context.get_continuous_state_vector().CopyToVector())

    def _calc_pose(self, context, output):
        output.set_value(pose_from_state(context.get_continuous_state_vector().CopyToVector()))

    def set_initial_state(self, context, x0: np.ndarray) -> None:
        context.get_mutable_continuous_state_vector().SetFromVector(np.asarray(x0, float))


def pose_from_state(x: np.ndarray) -> RigidTransform:
    q = np.asarray(x[Q], float)
    q = q / np.linalg.norm(q)
    return RigidTransform(RotationMatrix(Quaternion(q)), np.asarray(x[:3], float))
