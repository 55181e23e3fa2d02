"""CSV / JSON outputs, an independent recomputation of thrusts and body
rates from the JSON polynomials, and the TrajectoryPlanner system."""

import json

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from acdc_drake.core.waypoints import Waypoint
from acdc_drake.planning.config import PlannerConfig
from acdc_drake.planning.export import CSV_COLUMNS, write_csv, write_json
from acdc_drake.planning.system import TrajectoryPlanner
from acdc_drake.planning.tour import plan_tour

WAYPOINTS = [Waypoint([1.0, 0.8, 1.4], 0.3, "a"), Waypoint([6.5, 2.0, 1.5], -1.0, "b")]


@pytest.fixture(scope="module")
def plan(tmap):
    return plan_tour(WAYPOINTS, tmap, PlannerConfig())


def _independent_inputs(data, t):
    """Rotor thrusts and body rates from the JSON alone: polynomial
    derivatives with numpy, attitude from thrust direction and yaw (Z-X-Y
    construction), body rates by differencing the rotation matrices."""
    breaks = np.array(data["position"]["breaks"])
    C = np.array(data["position"]["coefficients"])  # piece, power, xyz
    k = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, len(C) - 1)
    tau = t - breaks[k]

    def deriv(order):
        out = np.zeros((len(t), 3))
        for piece in np.unique(k):
            sel = k == piece
            for c in range(3):
                out[sel, c] = P.polyval(tau[sel], P.polyder(C[piece, :, c], order) if order else C[piece, :, c])
        return out

    yb = np.array(data["yaw"]["breaks"])
    yc = np.array(data["yaw"]["coefficients"])
    ky = np.clip(np.searchsorted(yb, t, side="right") - 1, 0, len(yc) - 1)
    yaw = np.array([P.polyval(ti - yb[j], yc[j]) for ti, j in zip(t, ky)])
    veh = data["vehicle"]
    g = veh["gravity"]
    f = deriv(2) + [0, 0, g]
    z = f / np.linalg.norm(f, axis=1)[:, None]
    xc = np.stack([np.cos(yaw), np.sin(yaw), 0 * yaw], axis=1)
    y = np.cross(z, xc)
    y /= np.linalg.norm(y, axis=1)[:, None]
    x = np.cross(y, z)
    R = np.stack([x, y, z], axis=-1)
    dt = t[1] - t[0]
    W = np.einsum("tji,tjk->tik", R, np.gradient(R, dt, axis=0))
    w = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=1)
    wd = np.gradient(w, dt, axis=0)
    J = np.array(veh["inertia"])
    tau_b = J * wd + np.cross(w, J * w)
    r = np.array(veh["rotor_positions"])
    A = np.vstack([np.ones(4), r[:, 1], -r[:, 0], veh["torque_coefficient"] * np.array(veh["rotor_spin"])])
    wrench = np.column_stack([veh["mass_kg"] * np.linalg.norm(f, axis=1), tau_b])
    return deriv(0), np.linalg.solve(A, wrench.T).T, w


def test_csv_and_json_allow_an_independent_check(plan, tmp_path):
    s = plan.samples(1000.0)
    csv = write_csv(tmp_path / "t.csv", s)
    js = write_json(tmp_path / "t.json", plan.position, plan.yaw, plan.model, plan.chart)
    header = csv.read_text().splitlines()[0].split(",")
    assert header == CSV_COLUMNS
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert table.shape == (len(s["t"]), 15)
    assert np.allclose(np.diff(table[:-1, 0]), 1e-3) and 0 < table[-1, 0] - table[-2, 0] <= 1e-3  # ends at the end
    assert np.array_equal(table[:, 1:4], s["position"])  # full precision round trip
    data = json.loads(js.read_text())
    t = table[:, 0]
    pos, thrust, rates = _independent_inputs(data, t)
    assert np.allclose(pos, table[:, 1:4], atol=1e-9)
    # Finite differences need smooth neighbours: snap, hence angular
    # acceleration and rotor thrust, may jump at the breaks (C3 pieces).
    breaks = np.array(data["position"]["breaks"])
    far = np.min(np.abs(t[:, None] - breaks[None, :]), axis=1) > 2.5e-3
    far[:5] = far[-5:] = False
    assert far.mean() > 0.9
    assert np.abs(thrust[far] - table[far, 11:15]).max() < 2e-3
    assert np.abs(rates[far] - s["body_rates"][far]).max() < 2e-3


def test_trajectory_planner_system_plans_once(tmap, plan, monkeypatch):
    from pydrake.systems.framework import DiagramBuilder

    import acdc_drake.planning.system as planner_system

    calls = []
    real_plan_tour = planner_system.plan_tour
    monkeypatch.setattr(planner_system, "plan_tour", lambda *a, **k: calls.append(1) or real_plan_tour(*a, **k))
    system = TrajectoryPlanner(tmap, PlannerConfig())
    ctx = system.CreateDefaultContext()
    system.get_input_port(0).FixValue(ctx, WAYPOINTS)
    pos = system.GetOutputPort("position_trajectory").Eval(ctx)
    yaw = system.GetOutputPort("yaw_trajectory").Eval(ctx)
    system.GetOutputPort("position_trajectory").Eval(ctx)
    assert len(calls) == 1  # the plan is a cache entry on the waypoints
    assert pos.end_time() == pytest.approx(plan.duration, rel=1e-6)
    assert np.allclose(pos.value(0.0).ravel(), WAYPOINTS[0].position)
    assert np.allclose(pos.value(pos.end_time()).ravel(), WAYPOINTS[1].position)
    assert yaw.value(0.0)[0, 0] == pytest.approx(0.3)
    t = 0.37 * pos.end_time()
    assert np.allclose(pos.value(t).ravel(), plan.position.evaluate(np.array([t]))[0], atol=1e-6)
    builder = DiagramBuilder()
    builder.AddSystem(system)
    builder.Build()


def test_json_reads_back_as_the_plan_drake_trajectories(plan, tmp_path):
    from acdc_drake.planning.export import read_json

    js = write_json(tmp_path / "t.json", plan.position, plan.yaw, plan.model, plan.chart)
    position, yaw = read_json(js)
    want_p, want_yaw = plan.position_trajectory(), plan.yaw_trajectory()
    assert position.start_time() == want_p.start_time() and position.end_time() == want_p.end_time()
    for t in np.linspace(want_p.start_time(), want_p.end_time(), 97):
        assert np.allclose(position.value(t), want_p.value(t), atol=1e-12)
        assert np.allclose(position.EvalDerivative(t, 2), want_p.EvalDerivative(t, 2), atol=1e-9)
        assert abs(yaw.value(t)[0, 0] - want_yaw.value(t)[0, 0]) < 1e-9


def test_the_plan_figure_draws_a_box_that_is_a_line_seen_from_above(plan, tmp_path):
    import copy

    from acdc_drake.planning.corridor import Box
    from acdc_drake.planning.figures import plot_plan

    flat = copy.copy(plan)
    # A vertical move with no width: its outline from above is a line.
    up = Box(np.array([1.0, 1.0, 0.5]), np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]),
             np.zeros(3), np.array([1.0, 0.0, 0.0]))
    flat.boxes = list(plan.boxes) + [up]
    out = plot_plan(flat, plan.samples(100.0), tmp_path / "plan.png")
    assert out.stat().st_size > 10_000
