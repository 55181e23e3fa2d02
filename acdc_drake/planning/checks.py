"""Dense (1 kHz) checks of a planned trajectory against the hard limits.

The planner only constrains samples; these checks decide what is reported.
`violation_ratio` is the largest violation of any limit divided by the
limit's scale (rotor thrusts: the maximum thrust; body rates, speed,
acceleration, tilt: the limit itself); 0 when every limit holds.
"""

from __future__ import annotations

import numpy as np

from acdc_drake.core.errors import AcdcSolverError
from acdc_drake.core.vehicle import QuadrotorModel
from acdc_drake.planning.quadrotor import (
    flat_to_inputs,
    transport_bounds,
    transported_frame_inputs,
)


def _yaw_samples(yaw, t):
    if yaw is None:
        z = np.zeros_like(t)
        return z, z, z
    if np.isscalar(yaw):
        return np.full_like(t, float(yaw)), np.zeros_like(t), np.zeros_like(t)
    return yaw.evaluate(t, 0), yaw.evaluate(t, 1), yaw.evaluate(t, 2)


def sample_times(duration: float, rate_hz: float) -> np.ndarray:
    n = int(np.floor(duration * rate_hz + 1e-9)) + 1
    t = np.arange(n) / rate_hz
    if duration - t[-1] > 1e-12:
        t = np.append(t, duration)
    return t


def _per_sample(t, traj, piece_caps, global_cap: float):
    """The limit in force at each sample time: the piece's own (pace) limit
    where it has one (> 0), the global one elsewhere; inf where neither."""
    g = global_cap if global_cap > 0 else np.inf
    if piece_caps is None:
        return np.full(len(t), g)
    caps = np.asarray(piece_caps, float)
    caps = np.where(caps > 0, np.minimum(caps, g), g)
    k = np.clip(np.searchsorted(traj.breaks, t, side="right") - 1, 0, len(caps) - 1)
    return caps[k]


def _ratio(value, cap) -> float:
    limited = np.isfinite(cap)
    if not np.any(limited):
        return 0.0
    return float(np.max((value[limited] - cap[limited]) / cap[limited]))


def evaluate_limits(traj, model: QuadrotorModel, limits, rate_hz: float = 1000.0, yaw=None,
                    yaw_rate_max: float = 0.0, chart: str = "zxy", piece_speed_max=None, piece_acc_max=None,
                    piece_yaw_rate_max=None) -> dict:
    """Sample `traj` (anything with .duration and .evaluate(t, order)) at
    rate_hz and compute the flatness quantities and the violation ratios.
    piece_*_max (one value per piece of `traj`, <= 0 for none) add the
    pace limits of each piece to the global ones."""
    t = sample_times(traj.duration, rate_hz)
    if hasattr(traj, "evaluate_orders"):
        d = traj.evaluate_orders(t, range(5))
    else:
        d = [traj.evaluate(t, m) for m in range(5)]
    psi, dpsi, ddpsi = _yaw_samples(yaw, t)
    if chart == "transport_bounds":
        return _bound_ratios(model, limits, d, _per_sample(t, traj, piece_speed_max, limits.speed_max),
                             _per_sample(t, traj, piece_acc_max, limits.acc_max))
    if chart == "transport":
        r = transported_frame_inputs(model, d[2], d[3], d[4])
        psi = r["yaw"]
        dpsi = np.gradient(np.unwrap(psi), t) if len(t) > 1 else np.zeros_like(t)
    else:
        r = flat_to_inputs(model, d[2], d[3], d[4], psi, dpsi, ddpsi, chart)
    rotor = r["rotor_thrusts"]
    w = r["body_rates"]
    speed = np.linalg.norm(d[1], axis=1)
    acc = np.linalg.norm(d[2], axis=1)
    tilt = np.degrees(np.arccos(np.clip(r["z_body"][:, 2], -1, 1)))
    ratios = {
        "rotor_thrust_max": (rotor.max() - limits.thrust_max_N) / limits.thrust_max_N,
        "rotor_thrust_min": (limits.thrust_min_N - rotor.min()) / limits.thrust_max_N,
        "body_rate_xy": (np.abs(w[:, :2]).max() - limits.body_rate_xy) / limits.body_rate_xy,
        "body_rate_z": (np.abs(w[:, 2]).max() - limits.body_rate_z) / limits.body_rate_z,
    }
    speed_cap = _per_sample(t, traj, piece_speed_max, limits.speed_max)
    acc_cap = _per_sample(t, traj, piece_acc_max, limits.acc_max)
    if np.any(np.isfinite(speed_cap)):
        ratios["speed"] = _ratio(speed, speed_cap)
    if np.any(np.isfinite(acc_cap)):
        ratios["acceleration"] = _ratio(acc, acc_cap)
    if 0 < limits.tilt_max_deg < 180:
        ratios["tilt"] = (tilt.max() - limits.tilt_max_deg) / limits.tilt_max_deg
    yaw_cap = _per_sample(t, traj, piece_yaw_rate_max, yaw_rate_max)
    if np.any(np.isfinite(yaw_cap)):
        ratios["yaw_rate"] = _ratio(np.abs(dpsi), yaw_cap)
    ratios = {k: max(0.0, float(v)) for k, v in ratios.items()}
    return {
        "t": t,
        "position": d[0],
        "velocity": d[1],
        "acceleration": d[2],
        "jerk": d[3],
        "snap": d[4],
        "yaw": psi,
        "yaw_rate": dpsi,
        "rotor_thrusts": rotor,
        "body_rates": w,
        "speed": speed,
        "tilt_deg": tilt,
        "ratios": ratios,
        "violation_ratio": max(ratios.values()),
    }


def _bound_ratios(model, limits, d, speed_cap, acc_cap) -> dict:
    """Fast, vectorised and conservative: the sufficient conditions of
    `transport_bounds` (used while searching a time scale)."""
    b = transport_bounds(model, d[2], d[3], d[4])
    ratios = {
        "rotor_thrust_max": (b["rotor_upper"].max() - limits.thrust_max_N) / limits.thrust_max_N,
        "rotor_thrust_min": (limits.thrust_min_N - b["rotor_lower"].min()) / limits.thrust_max_N,
        "body_rate_xy": (np.sqrt(b["rate_xy2"].max()) - limits.body_rate_xy) / limits.body_rate_xy,
    }
    if np.any(np.isfinite(speed_cap)):
        ratios["speed"] = _ratio(np.linalg.norm(d[1], axis=1), speed_cap)
    if np.any(np.isfinite(acc_cap)):
        ratios["acceleration"] = _ratio(np.linalg.norm(d[2], axis=1), acc_cap)
    ratios = {k: max(0.0, float(v)) for k, v in ratios.items()}
    return {"ratios": ratios, "violation_ratio": max(ratios.values())}


def check_plan_meets_constraints(plan, solver=None) -> None:
    """AcdcSolverError when the planner fell back to its warm start because
    no solve met the constraints and that warm start breaks one of them
    (the piece-duration bounds, which only the nonlinear program holds)."""
    status = str(plan.status)
    if plan.optimal or "warm start only" not in status:
        return
    if "infeasible" in status.lower():
        raise AcdcSolverError(f"planner: no solution meets the constraints ({status[:300]}); relax "
                              "planning.solver or planning.limits")
    if solver is not None:
        d = np.asarray(plan.position.durations, float)
        if d.max() > solver.max_piece_s * (1 + 1e-6) or d.min() < solver.min_piece_s * (1 - 1e-6):
            raise AcdcSolverError(
                f"planner: no solve met the constraints and the fallback has pieces of {d.min():.2f}-{d.max():.2f} s, "
                f"outside planning.solver min_piece_s {solver.min_piece_s:g} / max_piece_s {solver.max_piece_s:g}; "
                "widen that range"
            )
