"""MPCC controller: stability from perturbed starts, tracking, gust
recovery, saturation, infeasible references and solver failure."""

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from acdc_drake.control import reference as refs
from acdc_drake.control.config import ControllerConfig
from acdc_drake.control.controller import MODES, check_reference_feasible
from acdc_drake.control.dynamics import QuadrotorDynamics, hover_state
from acdc_drake.control.flight import Gust, fly, tracking_metrics
from acdc_drake.control.mpcc import MpccSolver
from acdc_drake.control.reference import ReferencePath
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.vehicle import load_vehicle


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("indoor_quad")


def _path(named):
    return ReferencePath(named.position, named.yaw)


def _closed_loop(solver, model, x, seconds, period=0.01):
    """The pure core against the numpy model (no diagram), returning the
    trajectory of states and the commands."""
    u = np.full(4, model.vehicle.hover_thrust_n())
    xs, us = [], []
    for i in range(int(round(seconds / period))):
        step = solver.solve(x[:17], u, plan_time=i * period)
        assert step.success, step.status
        u = step.command
        x = model.step(x, u, period, 4)
        x[3:7] /= np.linalg.norm(x[3:7])
        xs.append(x.copy())
        us.append(u.copy())
    return np.array(xs), np.array(us)


@pytest.mark.parametrize(
    "offset, rpy, velocity",
    [
        ((0.4, -0.3, 0.25), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
        ((0.0, 0.0, 0.0), (0.35, -0.3, 0.6), (0.0, 0.0, 0.0)),
        ((-0.2, 0.2, -0.2), (0.1, 0.2, -0.4), (1.0, -0.8, 0.5)),
    ],
    ids=["displaced", "tilted_and_yawed", "moving"],
)
def test_hover_is_recovered_from_perturbed_starts(vehicle, offset, rpy, velocity):
    target = np.array([0.0, 0.0, 1.2])
    path = _path(refs.hover_reference(tuple(target), yaw=0.0, duration=4.0))
    cfg = ControllerConfig(control_period_s=0.02)  # 50 Hz, the slow end of the range
    solver = MpccSolver(vehicle, cfg, path)
    x0 = hover_state(vehicle, target + np.array(offset))
    x0[3:7] = RollPitchYaw(*rpy).ToQuaternion().wxyz()
    x0[7:10] = velocity
    xs, us = _closed_loop(solver, QuadrotorDynamics(vehicle), x0, 3.0, period=cfg.control_period_s)
    final_err = np.linalg.norm(xs[-1, :3] - target)
    assert final_err < 0.02, final_err
    assert np.linalg.norm(xs[-1, 7:10]) < 0.05
    yaw = np.arctan2(2 * (xs[-1, 3] * xs[-1, 6] + xs[-1, 4] * xs[-1, 5]), 1 - 2 * (xs[-1, 5] ** 2 + xs[-1, 6] ** 2))
    assert abs(yaw) < 0.03
    assert np.all(us >= vehicle.rotor_thrust_min_n - 1e-9) and np.all(us <= vehicle.rotor_thrust_max_n + 1e-9)


def test_program_is_built_once_and_updated_in_place(vehicle):
    path = _path(refs.minimum_jerk())
    solver = MpccSolver(vehicle, ControllerConfig(), path)
    prog = solver.prog
    counts = (len(prog.GetAllConstraints()), len(prog.GetAllCosts()), prog.num_vars())
    _closed_loop(solver, QuadrotorDynamics(vehicle), hover_state(vehicle, path.position(0.0)), 0.3)
    assert solver.prog is prog
    assert (len(prog.GetAllConstraints()), len(prog.GetAllCosts()), prog.num_vars()) == counts
    assert solver.N * solver.h >= 1.0  # horizon of at least one second


def test_tracks_a_minimum_jerk_move_in_the_drake_diagram(vehicle):
    path = _path(refs.minimum_jerk())
    flight = fly(path, vehicle, ControllerConfig(), duration_s=path.duration + 0.3)
    m = tracking_metrics(flight)
    assert m["rmse_m"] < 0.01 and m["max_err_m"] < 0.02, m
    assert m["final_err_m"] < 0.01
    assert m["solver_failures"] == 0 and not m["fallback_engaged"]


def test_recovers_from_a_gust(vehicle):
    """A 4 m/s draught for 1 s pushes the hovering vehicle; it comes back."""
    target = (0.0, 0.0, 1.2)
    path = _path(refs.hover_reference(target, duration=6.0))
    gust = Gust(start_s=1.0, duration_s=1.0, velocity_m_s=np.array([4.0, 0.0, 0.0]))
    flight = fly(path, vehicle, ControllerConfig(control_period_s=0.02), duration_s=4.0, extra_gusts=[gust])
    err = np.linalg.norm(flight.positions - np.array(target), axis=1)
    during = (flight.times > 1.0) & (flight.times < 2.5)
    assert err[during].max() > 0.005  # the gust did push it
    assert err[during].max() < 0.15
    assert err[flight.times > 3.7].max() < 0.01
    assert not tracking_metrics(flight)["fallback_engaged"]


def test_saturation_is_handled(vehicle):
    """Starting 1.2 m below the hover point and falling at 2 m/s needs more
    than the rotors give: the commands saturate at the limit, stay within it,
    and the vehicle still arrives without the fallback."""
    target = np.array([0.0, 0.0, 1.6])
    path = _path(refs.hover_reference(tuple(target), duration=5.0))
    x0 = hover_state(vehicle, target - [0.0, 0.0, 1.2])
    x0[9] = -2.0
    flight = fly(path, vehicle, ControllerConfig(control_period_s=0.02), duration_s=3.0, x0=x0)
    cmds = np.asarray(flight.log.commands)
    assert cmds.max() >= vehicle.rotor_thrust_max_n - 1e-6  # saturated
    assert cmds.max() <= vehicle.rotor_thrust_max_n + 1e-9 and cmds.min() >= vehicle.rotor_thrust_min_n - 1e-9
    assert np.linalg.norm(flight.positions[-1] - target) < 0.03
    m = tracking_metrics(flight, plan_only=False)
    assert m["max_rotor_thrust_ratio"] <= 1.0 + 1e-9 and not m["fallback_engaged"]


def test_infeasible_reference_is_rejected_before_take_off(vehicle):
    fast = refs.time_scaled(refs.minimum_jerk(), 4.0)
    with pytest.raises(AcdcInputError, match="slow the trajectory down"):
        check_reference_feasible(_path(fast), vehicle, name=fast.name)
    with pytest.raises(AcdcInputError, match="indoor_quad"):
        fly(_path(fast), vehicle, ControllerConfig())
    # The nominal version passes and reports its margins.
    margins = check_reference_feasible(_path(refs.minimum_jerk()), vehicle)
    assert 0.0 < margins["thrust_ratio"] < 0.9


class _FailingSolver(MpccSolver):
    """Boundary mock: the QP starts failing after `good_steps` steps."""

    def __init__(self, *args, good_steps=80, **kw):
        super().__init__(*args, **kw)
        self.calls = 0
        self.good_steps = good_steps

    def solve(self, *args, **kw):
        self.calls += 1
        step = super().solve(*args, **kw)
        if self.calls > self.good_steps:
            step.success = False
            step.status = "injected failure"
        return step


def test_solver_failure_leads_to_hover_and_land(vehicle):
    cfg = ControllerConfig()
    path = _path(refs.circle())
    solver = _FailingSolver(vehicle, cfg, path)
    flight = fly(path, vehicle, cfg, duration_s=9.0, solver=solver)
    modes = flight.log.mode
    assert modes[0] == "tracking"
    switch = next(i for i, m in enumerate(modes) if m != "tracking")
    # It gives up after the configured number of consecutive failures.
    assert switch == 80 + cfg.max_consecutive_solver_failures - 1
    assert {"hover", "landing", "landed"} <= set(modes[switch:])
    assert all(m in MODES and m != "tracking" for m in modes[switch:])
    t_switch = flight.log.times[switch]
    p_switch = flight.positions[np.searchsorted(flight.times, t_switch)]
    final = flight.positions[-1]
    assert abs(final[2] - cfg.floor_z_m) < 0.05
    assert np.linalg.norm(final[:2] - p_switch[:2]) < 0.5  # lands near where it stopped
    assert np.all(np.isfinite(flight.states))
    assert np.linalg.norm(flight.states[-1, 7:10]) < 0.1


def test_cli_reports_bad_vehicle_in_one_line(capsys):
    from acdc_drake.cli import main

    code = main(["fly", "--trajectory", "hover", "--vehicle", "no_such_quad"])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no_such_quad" in err[0]


@pytest.mark.slow
def test_cli_flies_and_writes_outputs(tmp_path):
    from acdc_drake.cli import main

    code = main(["fly", "--trajectory", "min_jerk", "--hardware", "--out_dir", str(tmp_path)])
    assert code == 0
    import json

    metrics = json.loads((tmp_path / "flight_metrics.json").read_text())
    assert metrics["hardware"]["rmse_m"] < 0.05 and (tmp_path / "flight.png").stat().st_size > 10000


def test_controller_takes_the_plan_from_trajectory_ports(vehicle):
    """Wired like the mission: PiecewisePolynomial position and yaw
    trajectories arrive on abstract input ports (as from TrajectoryPlanner)."""
    from pydrake.common.value import AbstractValue
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantValueSource

    from acdc_drake.control.flight import add_closed_loop, flight_result

    named = refs.minimum_jerk(duration=3.0, start=(0, 0, 1), goal=(1.0, 0.5, 1.3))
    builder = DiagramBuilder()
    loop = add_closed_loop(builder, vehicle, ControllerConfig(control_period_s=0.02))
    pos = builder.AddSystem(ConstantValueSource(AbstractValue.Make(named.position)))
    yaw = builder.AddSystem(ConstantValueSource(AbstractValue.Make(named.yaw)))
    builder.Connect(pos.get_output_port(), loop.controller.GetInputPort("position_trajectory"))
    builder.Connect(yaw.get_output_port(), loop.controller.GetInputPort("yaw_trajectory"))
    diagram = builder.Build()
    sim = Simulator(diagram)
    loop.set_initial_state(sim.get_mutable_context(), hover_state(vehicle, (0, 0, 1)))
    sim.AdvanceTo(3.3)
    flight = flight_result(loop, sim.get_context())
    assert np.linalg.norm(flight.states[-1, :3] - [1.0, 0.5, 1.3]) < 0.02
    assert flight.log.mode[0] == "tracking" and all(m == "tracking" for m in flight.log.mode)
    # One record per control step, the last one (3.28 s) included.
    assert np.allclose(np.diff(flight.log.times), 0.02) and flight.log.times[-1] == pytest.approx(3.28)


def test_the_controller_compensates_the_rigs_nominal_latency_unless_told(vehicle):
    from pydrake.systems.framework import DiagramBuilder

    from acdc_drake.control.config import HardwareConfig
    from acdc_drake.control.flight import add_closed_loop

    path = _path(refs.minimum_jerk(duration=2.0, start=(0, 0, 1), goal=(1.0, 0.0, 1.0)))

    def compensation(config, hardware):
        loop = add_closed_loop(DiagramBuilder(), vehicle, config, hardware, reference=path)
        return loop.controller.config.latency_compensation_s

    rig = HardwareConfig(latency_s=0.02)
    assert compensation(ControllerConfig(), rig) == 0.02
    assert compensation(ControllerConfig(), None) == 0.0
    assert compensation(ControllerConfig(latency_compensation_s=0.0), rig) == 0.0
    assert compensation(ControllerConfig(latency_compensation_s=0.01), rig) == 0.01
