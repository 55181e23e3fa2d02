"""Vehicle files and the quadrotor plant: validation against pydrake's
QuadrotorPlant, hover, energy, thrust limits and motor lag."""

import math

import numpy as np
import pytest
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from acdc_drake.control.dynamics import NX, QuadrotorDynamics, hover_state
from acdc_drake.control.plant import QuadrotorPlant
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.vehicle import VehicleParams, load_vehicle


def _simulate(system, x0, u, t_final, accuracy=1e-10):
    builder = DiagramBuilder()
    plant = builder.AddSystem(system)
    source = builder.AddSystem(ConstantVectorSource(np.asarray(u, float)))
    builder.Connect(source.get_output_port(), plant.get_input_port(0))
    simulator = Simulator(builder.Build())
    ctx = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    ctx.get_mutable_continuous_state_vector().SetFromVector(x0)
    simulator.get_mutable_integrator().set_target_accuracy(accuracy)
    simulator.AdvanceTo(t_final)
    return ctx.get_continuous_state_vector().CopyToVector()


def test_shipped_vehicle_files_load_and_cpc_matches_shared_source(shared_dir):
    indoor = load_vehicle("indoor_quad")
    assert 0.5 <= indoor.mass_kg <= 0.8 and 0.1 <= indoor.arm_length_m <= 0.15
    assert 4 * indoor.rotor_thrust_max_n / (indoor.mass_kg * indoor.gravity_m_s2) > 2.0
    cpc = load_vehicle("cpc_quad")
    from pydrake.common.yaml import yaml_load

    source = yaml_load(filename=str(shared_dir / "benchmarks" / "togt" / "cpc_quad.yaml"))
    assert cpc.mass_kg == source["mass"]
    assert cpc.inertia_kgm2 == source["inertia"]
    assert cpc.rotor_thrust_max_n == source["thrust_max"] and cpc.rotor_thrust_min_n == source["thrust_min"]
    assert cpc.body_rate_max_rad_s == source["omega_max"]
    assert cpc.torque_coefficient_m == source["torCoeff"] and cpc.gravity_m_s2 == source["gravity"]
    # The mixing matrix T_bm quoted in the source file's comment.
    T_bm = np.array([[1, 1, 1, 1], [0.15, -0.15, -0.15, 0.15], [-0.15, -0.15, 0.15, 0.15], [0.05, -0.05, 0.05, -0.05]])
    np.testing.assert_allclose(cpc.mixer(), T_bm)


def test_bad_vehicle_inputs_are_input_errors(tmp_path):
    with pytest.raises(AcdcInputError, match="no file"):
        load_vehicle("no_such_vehicle")
    bad = tmp_path / "weak.yaml"
    bad.write_text("name: weak\nmass_kg: 2.0\nrotor_thrust_max_n: 1.0\n")
    with pytest.raises(AcdcInputError, match="cannot lift"):
        load_vehicle(str(bad))
    typo = tmp_path / "typo.yaml"
    typo.write_text("name: typo\nmass_kgs: 0.5\n")
    with pytest.raises(AcdcInputError, match="typo.yaml"):
        load_vehicle(str(typo))


def test_matches_pydrake_quadrotor_plant():
    """Drake's QuadrotorPlant ('+' layout, kF = 1 so inputs are thrusts, no
    drag, instantaneous rotors): with our motor states started at the
    constant commands both models describe the same rigid body."""
    from pydrake.examples import QuadrotorPlant as DrakeQuadrotorPlant

    L, m, I, kM = 0.15, 0.775, np.diag([0.0015, 0.0025, 0.0035]), 0.0245
    vehicle = VehicleParams(
        name="drake_example", mass_kg=m, gravity_m_s2=9.81, inertia_kgm2=list(np.diag(I)),
        rotor_positions_m=[[L, 0], [0, L], [-L, 0], [0, -L]], rotor_spin=[1, -1, 1, -1], torque_coefficient_m=kM,
        rotor_thrust_min_n=0.0, rotor_thrust_max_n=50.0, linear_drag_n_s_m=[0, 0, 0],
    )
    u = np.array([2.0, 1.9, 1.95, 1.85])
    rpy0, rpy_dot0 = np.array([0.1, -0.05, 0.3]), np.array([0.2, 0.1, -0.3])
    x_drake = np.concatenate([[0, 0, 1], rpy0, [0.3, -0.2, 0.1], rpy_dot0])
    rpy = RollPitchYaw(rpy0)
    x_ours = np.zeros(NX)
    x_ours[:3] = [0, 0, 1]
    x_ours[3:7] = rpy.ToQuaternion().wxyz()
    x_ours[7:10] = [0.3, -0.2, 0.1]
    x_ours[10:13] = rpy.CalcAngularVelocityInChildFromRpyDt(rpy_dot0)
    x_ours[13:17] = u
    xd = _simulate(DrakeQuadrotorPlant(m, L, I, 1.0, kM), x_drake, u, 1.0)
    xo = _simulate(QuadrotorPlant(vehicle), x_ours, u, 1.0)
    np.testing.assert_allclose(xo[:3], xd[:3], atol=1e-6)
    np.testing.assert_allclose(xo[7:10], xd[6:9], atol=1e-6)
    from acdc_drake.control.dynamics import quat_to_rotation

    np.testing.assert_allclose(quat_to_rotation(xo[3:7]), RollPitchYaw(xd[3:6]).ToRotationMatrix().matrix(), atol=1e-6)
    # The motion is far from trivial (it tumbles), so agreement means something.
    assert np.linalg.norm(xd[:3] - [0, 0, 1]) > 1.0


def test_hover_is_an_equilibrium():
    vehicle = load_vehicle("indoor_quad")
    x0 = hover_state(vehicle, (0.5, -0.2, 1.3), yaw=0.7)
    x = _simulate(QuadrotorPlant(vehicle), x0, np.full(4, vehicle.hover_thrust_n()), 3.0, 1e-8)
    np.testing.assert_allclose(x, x0, atol=1e-8)


def test_energy_conserved_without_thrust_or_drag_and_dissipated_by_drag():
    cpc = load_vehicle("cpc_quad")  # rotor_thrust_min 0: rotors can be off
    model_free = QuadrotorDynamics(cpc.scaled(linear_drag_n_s_m=[0.0, 0.0, 0.0]))
    x = np.zeros(NX)
    x[3:7] = RollPitchYaw(0.3, -0.2, 0.5).ToQuaternion().wxyz()
    x[7:10] = [1.0, -0.5, 2.0]
    x[10:13] = [3.0, -2.0, 1.0]  # tumbling: the gyroscopic term must conserve energy too
    e0 = model_free.energy(x)
    xf = x.copy()
    for _ in range(1000):
        xf = model_free.step(xf, np.zeros(4), 1e-3)
    assert abs(model_free.energy(xf) - e0) < 1e-6 * max(1.0, abs(e0))
    assert np.linalg.norm(xf[10:13]) > 1.0  # still spinning
    # Same through the Drake system, with drag: energy only falls.
    energies = []
    xs = x.copy()
    for _ in range(4):
        plant = QuadrotorPlant(cpc)
        xs = _simulate(plant, xs, np.zeros(4), 0.25, 1e-9)
        energies.append(plant.model.energy(xs))
    assert all(b < a for a, b in zip([e0] + energies, energies))


def test_thrust_commands_are_clamped_and_motors_lag():
    vehicle = load_vehicle("indoor_quad")
    x0 = hover_state(vehicle, (0, 0, 1))
    x0[13:17] = vehicle.rotor_thrust_min_n
    tau = vehicle.motor_time_constant_s
    # A step to 10 N (above the 4 N limit): the rotor heads for 4 N, not 10.
    x_tau = _simulate(QuadrotorPlant(vehicle), x0, np.full(4, 10.0), tau, 1e-9)
    expected = vehicle.rotor_thrust_max_n + (vehicle.rotor_thrust_min_n - vehicle.rotor_thrust_max_n) * math.exp(-1)
    np.testing.assert_allclose(x_tau[13:17], expected, rtol=1e-4)
    x_long = _simulate(QuadrotorPlant(vehicle), x0, np.full(4, 10.0), 10 * tau, 1e-9)
    assert np.all(x_long[13:17] <= vehicle.rotor_thrust_max_n + 1e-9)
    x_neg = _simulate(QuadrotorPlant(vehicle), hover_state(vehicle), np.full(4, -5.0), 10 * tau, 1e-9)
    assert np.all(x_neg[13:17] >= vehicle.rotor_thrust_min_n - 1e-9)
