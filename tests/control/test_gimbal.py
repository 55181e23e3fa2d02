"""The camera's pitch joint: it follows the planned pitch within
[-90, 0] deg, and the onboard footage looks where it points."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, LogVectorOutput
from pydrake.common.value import AbstractValue
from pydrake.trajectories import PiecewisePolynomial

from acdc_drake.control.plant import CameraGimbal


def _run(traj, t_end=2.0):
    builder = DiagramBuilder()
    gimbal = builder.AddSystem(CameraGimbal(time_constant_s=0.05))
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(traj)))
    builder.Connect(source.get_output_port(), gimbal.GetInputPort("pitch_trajectory"))
    log = LogVectorOutput(gimbal.GetOutputPort("camera_pitch"), builder, 0.01)
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.AdvanceTo(t_end)
    data = log.FindLog(sim.get_context())
    return data.sample_times(), data.data()[0]


def test_gimbal_follows_the_planned_pitch():
    ramp = PiecewisePolynomial.FirstOrderHold([0.0, 1.0, 2.0], [[0.0, -math.pi / 2, -math.pi / 2]])
    t, pitch = _run(ramp)
    assert pitch[0] == pytest.approx(0.0)
    assert pitch[-1] == pytest.approx(-math.pi / 2, abs=1e-3)
    # A first-order servo lags a ramp by its time constant times the rate.
    i = np.searchsorted(t, 0.5)
    assert pitch[i] == pytest.approx(-math.pi / 2 * (0.5 - 0.05), abs=0.01)


def test_gimbal_stays_within_its_range():
    too_far = PiecewisePolynomial.FirstOrderHold([0.0, 0.5, 1.0, 2.0], [[0.0, -2.5, 0.4, 0.4]])
    t, pitch = _run(too_far)
    assert pitch.min() >= -math.pi / 2 - 1e-12 and pitch.max() <= 1e-12
    assert pitch[-1] == pytest.approx(0.0, abs=1e-6)


def test_footage_uses_the_gimbal_pitch():
    from acdc_drake.control.dynamics import hover_state
    from acdc_drake.control.footage import onboard_camera_poses
    from acdc_drake.core.vehicle import load_vehicle

    class Hover:
        vehicle = load_vehicle("indoor_quad")
        times = np.array([0.0, 1.0])
        states = np.tile(hover_state(vehicle, np.array([1.0, 2.0, 1.5]), 0.3), (2, 1))

    times, poses = onboard_camera_poses(Hover(), 10.0, camera_pitch_rad=lambda t: -math.pi / 2 * np.asarray(t))
    first, last = poses[0].rotation().matrix()[:, 2], poses[-1].rotation().matrix()[:, 2]
    assert first[2] == pytest.approx(0.0, abs=1e-9)  # level at t = 0
    assert last[2] == pytest.approx(-1.0, abs=1e-9)  # straight down at t = 1
