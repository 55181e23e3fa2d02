"""The quadrotor as a Drake LeafSystem (continuous state, see `dynamics`)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.common.eigen_geometry import Quaternion
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from acdc_drake.control.dynamics import NX, Q, QuadrotorDynamics
from acdc_drake.core.vehicle import VehicleParams

# Layout of the plant's `model_variation` input: mass factor, principal
# inertia factors (3), per-rotor thrust-map gains (4).
MODEL_VARIATION_SIZE = 8


def varied_vehicle(vehicle: VehicleParams, variation: np.ndarray) -> VehicleParams:
    """`vehicle` with the mass and inertia factors of a `model_variation`."""
    v = np.asarray(variation, float)
    return vehicle.scaled(mass_kg=vehicle.mass_kg * float(v[0]),
                          inertia_kgm2=[float(j * s) for j, s in zip(vehicle.inertia_kgm2, v[1:4])])


def flown_model(vehicle: VehicleParams, thrust_map_gain: np.ndarray) -> QuadrotorDynamics:
    """The plant's dynamics: thrust limits hold for each rotor's real
    (gain-scaled) output."""
    model = QuadrotorDynamics(vehicle)
    model.t_min = vehicle.rotor_thrust_min_n * thrust_map_gain
    model.t_max = vehicle.rotor_thrust_max_n * thrust_map_gain
    return model


class QuadrotorPlant(LeafSystem):
    """Rigid-body quadrotor with first-order rotor dynamics.

    Input ports: `rotor_thrust_command` (4, N; clamped to the rotor limits),
    `wind_velocity` (3, m/s in world; optional, zero if unconnected),
    `model_variation` (8, optional: mass and inertia factors and rotor
    gains that replace `thrust_map_gain`; randomised flights draw it).
    Output ports: `state` (17: p, q, v, w_B, T), `pose` (RigidTransform X_WB).
    """

    def __init__(self, vehicle: VehicleParams, thrust_map_gain=None, initial_state=None):
        """`initial_state` (17) is the default state (e.g. at rest at the
        plan's start, so that SetRandomContext keeps it); else at the origin."""
        super().__init__()
        self.vehicle = vehicle
        # A per-rotor thrust-map error: the rotor produces gain * its nominal
        # thrust for the same command (the hardware rig uses this).
        self.thrust_map_gain = np.ones(4) if thrust_map_gain is None else np.asarray(thrust_map_gain, float)
        self.model = flown_model(vehicle, self.thrust_map_gain)
        self.command_port = self.DeclareVectorInputPort("rotor_thrust_command", 4)
        self.wind_port = self.DeclareVectorInputPort("wind_velocity", 3)
        self.variation_port = self.DeclareVectorInputPort("model_variation", MODEL_VARIATION_SIZE)
        # (model, rotor gains) of the flown vehicle, rebuilt only when the
        # variation input changes (once per flight).
        self._flown = self.DeclareCacheEntry(
            "flown_model", ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_flown),
            {self.variation_port.ticket()})
        if initial_state is None:
            x0 = np.zeros(NX)
            x0[3] = 1.0
        else:
            x0 = np.asarray(initial_state, float).copy()
        self.state_index = self.DeclareContinuousState(BasicVector(x0), 3, 3, NX - 6)
        self.DeclareVectorOutputPort("state", NX, self._calc_state, {self.all_state_ticket()})
        self.DeclareAbstractOutputPort(
            "pose", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose, {self.all_state_ticket()}
        )

    def _calc_flown(self, context, value):
        if not self.variation_port.HasValue(context):
            value.set_value((self.model, self.thrust_map_gain))
            return
        variation = np.asarray(self.variation_port.Eval(context), float)
        gain = variation[4:8].copy()
        value.set_value((flown_model(varied_vehicle(self.vehicle, variation), gain), gain))

    def flown(self, context) -> tuple[QuadrotorDynamics, np.ndarray]:
        """(dynamics, rotor thrust-map gains) of the vehicle flown in `context`."""
        return self._flown.Eval(context)

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = context.get_continuous_state_vector().CopyToVector()
        model, gain = self._flown.Eval(context)
        u = self.command_port.Eval(context) * gain
        wind = self.wind_port.Eval(context) if self.wind_port.HasValue(context) else None
        xdot = model.derivatives(x, u, wind_W=wind, quaternion_stabilisation=10.0)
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


class CameraGimbal(LeafSystem):
    """The camera's pitch joint on the quadrotor: a stabilised gimbal that
    follows a pitch trajectory through a first-order servo, its angle held
    in [min, max] (default [-90, 0] deg: level to straight down).  Roll and
    body pitch are stabilised away; the camera's heading is the body's.

    Input port `pitch_trajectory` (abstract PiecewisePolynomial, rad, plan
    time); output port `camera_pitch` (1, rad)."""

    def __init__(self, time_constant_s: float = 0.05, pitch_min_rad: float = -np.pi / 2, pitch_max_rad: float = 0.0):
        super().__init__()
        from pydrake.trajectories import PiecewisePolynomial

        if time_constant_s <= 0:
            raise ValueError("gimbal time constant must be > 0")
        self.tau, self.lo, self.hi = time_constant_s, pitch_min_rad, pitch_max_rad
        self.trajectory_port = self.DeclareAbstractInputPort("pitch_trajectory",
                                                             AbstractValue.Make(PiecewisePolynomial()))
        self.DeclareContinuousState(1)
        self.DeclareVectorOutputPort("camera_pitch", 1, self._calc_pitch, {self.all_state_ticket()})

    def command(self, context) -> float:
        traj = self.trajectory_port.Eval(context)
        if traj.get_number_of_segments() == 0:
            return 0.0
        t = min(max(context.get_time(), traj.start_time()), traj.end_time())
        return float(np.clip(traj.value(t)[0, 0], self.lo, self.hi))

    def DoCalcTimeDerivatives(self, context, derivatives):
        angle = context.get_continuous_state_vector().GetAtIndex(0)
        derivatives.get_mutable_vector().SetAtIndex(0, (self.command(context) - angle) / self.tau)

    def _calc_pitch(self, context, output):
        angle = context.get_continuous_state_vector().GetAtIndex(0)
        output.SetAtIndex(0, float(np.clip(angle, self.lo, self.hi)))
