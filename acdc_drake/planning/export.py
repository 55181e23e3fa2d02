"""Trajectory outputs: Drake PiecewisePolynomial, 1 kHz CSV, JSON with the
polynomial breaks and coefficients."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from acdc_drake.planning.polynomial import PiecewiseHermite

CSV_COLUMNS = ["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "yaw",
               "thrust_1", "thrust_2", "thrust_3", "thrust_4"]


def to_piecewise_polynomial(traj: PiecewiseHermite):
    """The position trajectory as a 3x1 Drake PiecewisePolynomial."""
    from pydrake.polynomial import Polynomial
    from pydrake.trajectories import PiecewisePolynomial

    coeffs = traj.coefficients()
    polys = [np.array([[Polynomial(coeffs[k, :, c])] for c in range(3)]) for k in range(len(coeffs))]
    return PiecewisePolynomial(polys, traj.breaks.tolist())


def write_csv(path, samples: dict) -> Path:
    """Columns t, x, y, z, vx, vy, vz, ax, ay, az, yaw, thrust_1..4 at full
    float precision (repr of every double)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    table = np.column_stack([
        samples["t"], samples["position"], samples["velocity"], samples["acceleration"],
        samples["yaw"], samples["rotor_thrusts"],
    ])
    np.savetxt(path, table, delimiter=",", header=",".join(CSV_COLUMNS), comments="", fmt="%.17g")
    return path


def write_json(path, traj: PiecewiseHermite, yaw=None, model=None, chart: str = "zxy", extra: dict | None = None) -> Path:
    """Breaks and monomial coefficients (local time, ascending powers) of
    every piece; the yaw spline's too; the vehicle model; the attitude chart."""
    import dataclasses

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = {
        "position": {
            "breaks": traj.breaks.tolist(),
            "coefficients": traj.coefficients().tolist(),  # [piece][power][xyz]
            "basis": "monomial in t - breaks[k], ascending powers",
        },
        "attitude_chart": chart,
    }
    if yaw is not None and not np.isscalar(yaw):
        data["yaw"] = {"breaks": yaw.times.tolist(), "coefficients": yaw.coefficients().tolist()}
    elif yaw is not None:
        data["yaw"] = {"constant": float(yaw)}
    if model is not None:
        data["vehicle"] = {k: (list(v) if isinstance(v, tuple) else v) for k, v in dataclasses.asdict(model).items()}
    if extra:
        data.update(extra)
    path.write_text(json.dumps(data, indent=1))
    return path


def read_json(path):
    """The (3x1 position, 1x1 yaw or None) Drake PiecewisePolynomials of a
    trajectory JSON that `write_json` wrote."""
    from pydrake.polynomial import Polynomial
    from pydrake.trajectories import PiecewisePolynomial

    data = json.loads(Path(path).read_text())
    pos = data["position"]
    coeffs = np.asarray(pos["coefficients"], float)  # [piece][power][xyz]
    position = PiecewisePolynomial([np.array([[Polynomial(c[:, i])] for i in range(3)]) for c in coeffs],
                                   list(pos["breaks"]))
    yaw = data.get("yaw")
    if yaw is None:
        return position, None
    if "constant" in yaw:
        t = [position.start_time(), position.end_time()]
        return position, PiecewisePolynomial.ZeroOrderHold(t, np.full((1, 2), float(yaw["constant"])))
    rows = np.asarray(yaw["coefficients"], float)
    return position, PiecewisePolynomial([np.array([[Polynomial(r)]]) for r in rows], list(yaw["breaks"]))
