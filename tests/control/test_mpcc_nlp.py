"""The MPCC's full nonlinear option (IPOPT): exact derivatives of its
Python evaluators, hover recovery from a perturbed start, agreement with the
RTI controller on the same reference, and the fallback when IPOPT fails.

The closed-loop tests use a 1 s horizon of 10 steps (the default is 20) and
IPOPT's iteration cap only (no wall-time limit, so that a busy machine does
not change the outcome) to stay short."""

import dataclasses

import numpy as np
import pytest
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.math import RollPitchYaw

from acdc_drake.control import reference as refs
from acdc_drake.control.config import ControllerConfig, MpccWeights
from acdc_drake.control.controller import MODES
from acdc_drake.control.dynamics import NX, QuadrotorDynamics, hover_state
from acdc_drake.control.flight import fly, tracking_metrics
from acdc_drake.control.mpcc import MpccSolver
from acdc_drake.control.mpcc_nlp import MpccNlpSolver, ShootingDynamics, make_mpcc_solver, tracking_cost
from acdc_drake.control.reference import ReferencePath
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.vehicle import load_vehicle


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("indoor_quad")


def _path(named):
    return ReferencePath(named.position, named.yaw)


def _nlp_config(**changes):
    base = dict(solver="ipopt_nlp", control_period_s=0.04, horizon_steps=10, horizon_step_s=0.1,
                ipopt_max_wall_time_s=0.0)
    base.update(changes)
    return ControllerConfig(**base)


def _central_differences(fun, y, eps=1e-6):
    g = np.zeros_like(y)
    for i in range(y.size):
        d = np.zeros_like(y)
        d.flat[i] = eps
        g.flat[i] = (fun(y + d) - fun(y - d)) / (2 * eps)
    return g


def test_tracking_cost_gradient_is_exact(vehicle):
    """Analytic gradient against central differences, with contour and lag
    weighted differently so that the tangent's dependence on progress counts."""
    path = _path(refs.circle())
    weights = MpccWeights(contour=300.0, lag=120.0)
    rng = np.random.default_rng(3)
    n = 6
    theta = np.linspace(2.0, 2.5, n)
    Y = np.zeros((n, 11))
    Y[:, 0:3] = path.position(theta) + rng.normal(0, 0.05, (n, 3))
    q = np.array([RollPitchYaw(*rng.normal(0, 0.2, 3)).ToQuaternion().wxyz() for _ in range(n)])
    Y[:, 3:7] = q * (1 + rng.normal(0, 0.01, (n, 1)))
    Y[:, 7:10] = rng.normal(0, 1.0, (n, 3))
    Y[:, 10] = theta + rng.normal(0, 0.01, n)
    clock = theta + 0.02
    value, grad = tracking_cost(Y, path, weights, clock)
    numeric = _central_differences(lambda y: tracking_cost(y, path, weights, clock)[0], Y)
    # The reference is interpolated linearly between 2 ms samples, while the
    # gradient uses the plan's own derivatives: difference progress over
    # several samples (10 ms) so that both see the smooth plan.
    numeric[:, 10] = _central_differences(lambda y: tracking_cost(y, path, weights, clock)[0], Y, eps=1e-2)[:, 10]
    assert np.allclose(grad, numeric, rtol=1e-3, atol=1e-6 * (1 + np.abs(numeric).max())), grad - numeric
    assert value > 0


def test_shooting_constraints_give_the_model_and_its_jacobian(vehicle):
    model = QuadrotorDynamics(vehicle)
    shooting = ShootingDynamics(model, 3, 0.05, 2)
    shooting.set_disturbance(np.array([0.1, -0.2, 0.3]), np.zeros(3))
    rng = np.random.default_rng(0)
    x = np.array([hover_state(vehicle, (0, 0, 1)) for _ in range(3)])
    x[:, 7:13] += rng.normal(0, 0.5, (3, 6))
    u = np.full((3, 4), vehicle.hover_thrust_n()) + rng.normal(0, 0.3, (3, 4))
    x_next = rng.normal(0, 1, NX)
    z = np.concatenate([x[1], u[1], x_next])
    expected = x_next - model.step(x[1], u[1], 0.05, 2, accel_W=shooting.accel_W, clamp_command=False)
    # Without the batch cache (a node on its own) and with it: same values.
    assert np.allclose(shooting.defect(1, z), expected)
    shooting.evaluate_batch(InitializeAutoDiff(np.concatenate([x.ravel(), u.ravel()])).ravel())
    assert np.allclose(shooting.defect(1, z), expected)
    out = shooting.defect(1, InitializeAutoDiff(z).ravel())
    assert np.allclose(ExtractValue(out).ravel(), expected)
    numeric = np.array([_central_differences(lambda zz: shooting.defect(1, zz)[i], z) for i in range(NX)])
    assert np.allclose(ExtractGradient(out), numeric, atol=1e-4)


def test_unknown_solver_or_bad_ipopt_settings_are_rejected(vehicle):
    path = _path(refs.hover_reference())
    with pytest.raises(AcdcInputError, match="controller.solver 'snopt'"):
        make_mpcc_solver(vehicle, ControllerConfig(solver="snopt"), path)
    with pytest.raises(AcdcInputError, match="ipopt_max_iter"):
        make_mpcc_solver(vehicle, _nlp_config(ipopt_max_iter=0), path)
    assert isinstance(make_mpcc_solver(vehicle, ControllerConfig(), path), MpccSolver)
    assert isinstance(make_mpcc_solver(vehicle, _nlp_config(), path), MpccNlpSolver)


@pytest.mark.parametrize("config, seconds", [
    (_nlp_config(), 1.6),  # 25 Hz, 10 horizon steps: short
    pytest.param(ControllerConfig(solver="ipopt_nlp", control_period_s=0.02, ipopt_max_wall_time_s=0.0), 2.0,
                 marks=pytest.mark.slow, id="default_horizon_50hz"),
], ids=["short_horizon_25hz", "default_horizon_50hz"])
def test_ipopt_recovers_hover_from_a_perturbed_start(vehicle, config, seconds):
    """Displaced 0.3 m, tilted and yawed: the NLP controller brings the
    vehicle back (pure core against the numpy model)."""
    target = np.array([0.0, 0.0, 1.2])
    path = _path(refs.hover_reference(tuple(target), duration=4.0))
    cfg = config
    solver = MpccNlpSolver(vehicle, cfg, path)
    model = QuadrotorDynamics(vehicle)
    x = hover_state(vehicle, target + np.array([0.2, -0.15, 0.15]))
    x[3:7] = RollPitchYaw(0.2, -0.15, 0.4).ToQuaternion().wxyz()
    u = np.full(4, vehicle.hover_thrust_n())
    errors = []
    for i in range(int(round(seconds / cfg.control_period_s))):
        step = solver.solve(x, u, plan_time=i * cfg.control_period_s)
        assert step.success, step.status
        u = step.command
        assert np.all(u >= vehicle.rotor_thrust_min_n - 1e-9) and np.all(u <= vehicle.rotor_thrust_max_n + 1e-9)
        x = model.step(x, u, cfg.control_period_s, 4)
        x[3:7] /= np.linalg.norm(x[3:7])
        errors.append(np.linalg.norm(x[:3] - target))
    errors = np.array(errors)
    assert errors[-1] < 0.03, errors[-1]
    assert errors.max() < 0.45  # no overshoot beyond the start offset (0.29 m) plus a margin
    assert np.linalg.norm(x[7:10]) < 0.1
    yaw = np.arctan2(2 * (x[3] * x[6] + x[4] * x[5]), 1 - 2 * (x[5] ** 2 + x[6] ** 2))
    assert abs(yaw) < 0.05


def test_ipopt_agrees_with_rti_on_a_line(vehicle):
    """The same short minimum-jerk line flown in the Drake diagram with
    either solver: both track it, and their flown paths agree to 2 cm."""
    named = refs.minimum_jerk(start=(0.0, 0.0, 1.0), goal=(0.6, 0.3, 1.2), duration=1.5)
    path = _path(named)
    flights = {}
    for solver in ("rti_osqp", "ipopt_nlp"):
        cfg = _nlp_config(solver=solver)
        flights[solver] = fly(path, vehicle, cfg, duration_s=1.6)
        m = tracking_metrics(flights[solver])
        assert m["solver_failures"] == 0 and not m["fallback_engaged"], (solver, m)
        assert m["rmse_m"] < 0.02 and m["max_err_m"] < 0.04, (solver, m)
    a, b = flights["rti_osqp"].positions, flights["ipopt_nlp"].positions
    n = min(len(a), len(b))
    assert np.max(np.linalg.norm(a[:n] - b[:n], axis=1)) < 0.02


def test_ipopt_failure_falls_back_to_hover_and_land_with_a_reason(vehicle):
    """An impossible limit: body rates capped at 0.01 rad/s while the
    vehicle starts yawing at 10 rad/s (rotor drag torque cannot stop it
    within the 0.2 s before the cap applies).  IPOPT fails, and after the configured
    number of failures the fallback takes over and says why."""
    stiff = dataclasses.replace(vehicle, body_rate_max_rad_s=[0.01, 0.01, 0.01])
    path = _path(refs.hover_reference((0.0, 0.0, 1.2), duration=3.0))
    cfg = _nlp_config(ipopt_max_iter=8)
    x0 = hover_state(stiff, (0.0, 0.0, 1.2))
    x0[12] = 10.0
    flight = fly(path, stiff, cfg, duration_s=0.3, x0=x0)
    log = flight.log
    n_fail = cfg.max_consecutive_solver_failures
    assert log.success[:n_fail] == [False] * n_fail
    assert log.mode[n_fail - 1] == "hover" and all(m in MODES and m != "tracking" for m in log.mode[n_fail - 1:])
    assert "'ipopt_nlp' failed 3 consecutive control steps" in log.fallback_reason
    assert "ipopt:" in log.fallback_reason and "max constraint violation" in log.fallback_reason
    assert tracking_metrics(flight)["fallback_reason"] == log.fallback_reason
    assert np.all(np.isfinite(flight.states))


def test_cli_reports_an_unknown_solver_in_one_line(capsys):
    from acdc_drake.cli import main

    code = main(["fly", "--trajectory", "hover", "--scenario_text", "{control: {solver: nope}}"])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "control.solver" in err[0] and "'nope'" in err[0] and "ipopt_nlp" in err[0]


def test_non_finite_state_fails_the_step_without_calling_ipopt(vehicle):
    """IPOPT's linear solver would crash the process on NaN: the step fails
    cleanly instead (and counts towards the fallback)."""
    solver = MpccNlpSolver(vehicle, _nlp_config(), _path(refs.hover_reference()))
    x = hover_state(vehicle, (0.0, 0.0, 1.0))
    x[7] = np.nan
    step = solver.solve(x, np.full(4, vehicle.hover_thrust_n()), plan_time=0.0)
    assert not step.success and "non-finite" in step.status
    assert np.allclose(step.command, vehicle.hover_thrust_n())
