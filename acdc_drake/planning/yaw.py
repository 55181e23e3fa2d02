"""Yaw: a C2 cubic spline through the unwrapped waypoint yaws at the times
the position trajectory passes the waypoints, at rest (zero yaw rate) at
both ends."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline


def unwrap_yaws(yaws) -> np.ndarray:
    """Yaws shifted by multiples of 2 pi so that every step is the short way
    round (in [-pi, pi])."""
    return np.unwrap(np.asarray(yaws, dtype=float))


@dataclass
class YawSpline:
    times: np.ndarray
    yaws: np.ndarray  # unwrapped

    def __post_init__(self):
        self.times = np.asarray(self.times, dtype=float)
        self.yaws = np.asarray(self.yaws, dtype=float)
        if len(self.times) < 2 or np.any(np.diff(self.times) <= 0):
            raise ValueError("yaw spline needs at least two strictly increasing pass times")
        self._spline = CubicSpline(self.times, self.yaws, bc_type="clamped")

    @property
    def duration(self) -> float:
        return float(self.times[-1] - self.times[0])

    def evaluate(self, t, order: int = 0) -> np.ndarray:
        t = np.clip(np.asarray(t, dtype=float), self.times[0], self.times[-1])
        return self._spline(t, order)

    def coefficients(self) -> np.ndarray:
        """(K, 4) monomial coefficients [c0, c1, c2, c3] in local time per piece."""
        return self._spline.c[::-1].T.copy()

    def peak_rate(self) -> float:
        """Largest |yaw rate| (rad/s): at the knots or at the stationary
        points of the (quadratic) rate of each piece."""
        c = self.coefficients()
        h = np.diff(self.times)
        cands = [np.abs(self.evaluate(self.times, 1))]
        with np.errstate(divide="ignore", invalid="ignore"):
            tau = -c[:, 2] / (3.0 * c[:, 3])
        inside = np.isfinite(tau) & (tau > 0) & (tau < h)
        rate = c[:, 1] + 2 * c[:, 2] * tau + 3 * c[:, 3] * tau**2
        cands.append(np.abs(rate[inside]))
        return float(max(np.max(x) if len(x) else 0.0 for x in cands))

    def to_piecewise_polynomial(self):
        from pydrake.polynomial import Polynomial
        from pydrake.trajectories import PiecewisePolynomial

        polys = [np.array([[Polynomial(row)]]) for row in self.coefficients()]
        return PiecewisePolynomial(polys, self.times.tolist())
