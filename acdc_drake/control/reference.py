"""Reference trajectories for the controller.

The planner hands over Drake `PiecewisePolynomial`s (position, and yaw);
`ReferencePath` samples them once on a fine grid so that the controller can
evaluate position, velocity and yaw at many progress values per step with
vectorised interpolation.  Analytic test curves live here too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from acdc_drake.core.errors import AcdcInputError


class ReferencePath:
    """A position trajectory p(t) and yaw psi(t) indexed by plan time t in
    [t_start, t_end]; beyond t_end the reference holds the final point."""

    def __init__(self, position: PiecewisePolynomial, yaw: PiecewisePolynomial | None = None, sample_dt: float = 0.002):
        if position.rows() != 3 or position.cols() != 1:
            raise AcdcInputError(f"reference position trajectory must be 3x1, got {position.rows()}x{position.cols()}")
        if yaw is not None and (yaw.rows() != 1 or yaw.cols() != 1):
            raise AcdcInputError(f"reference yaw trajectory must be 1x1, got {yaw.rows()}x{yaw.cols()}")
        self.position_trajectory = position
        self.yaw_trajectory = yaw
        self.t_start = float(position.start_time())
        self.t_end = float(position.end_time())
        n = max(2, int(math.ceil((self.t_end - self.t_start) / sample_dt)) + 1)
        self.times = np.linspace(self.t_start, self.t_end, n)
        vel = position.MakeDerivative(1)
        acc = position.MakeDerivative(2)
        self.p = np.array([position.value(t).ravel() for t in self.times])
        self.v = np.array([vel.value(t).ravel() for t in self.times])
        self.a = np.array([acc.value(t).ravel() for t in self.times])
        if not (np.all(np.isfinite(self.p)) and np.all(np.isfinite(self.v))):
            raise AcdcInputError("reference trajectory has non-finite samples")
        if yaw is None:
            self.yaw = np.zeros(n)
            self.yaw_rate = np.zeros(n)
        else:
            yaw_dot = yaw.MakeDerivative(1)
            self.yaw = np.array([yaw.value(min(max(t, yaw.start_time()), yaw.end_time()))[0, 0] for t in self.times])
            self.yaw_rate = np.array([yaw_dot.value(min(max(t, yaw.start_time()), yaw.end_time()))[0, 0] for t in self.times])
        self._dt = (self.t_end - self.t_start) / (n - 1)

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start

    def _interp(self, table: np.ndarray, theta: np.ndarray) -> np.ndarray:
        s = (np.clip(theta, self.t_start, self.t_end) - self.t_start) / self._dt
        i = np.minimum(s.astype(int), len(self.times) - 2)
        f = (s - i)[..., None] if table.ndim == 2 else s - i
        return table[i] * (1 - f) + table[i + 1] * f

    def evaluate(self, theta):
        """(position, velocity, yaw, yaw rate) at progress values theta; the
        velocity and yaw rate are zero past the end (the reference stops)."""
        theta = np.asarray(theta, dtype=float)
        past_end = (theta >= self.t_end)[..., None]
        p = self._interp(self.p, theta)
        v = np.where(past_end, 0.0, self._interp(self.v, theta))
        yaw = self._interp(self.yaw, theta)
        yaw_rate = np.where(theta >= self.t_end, 0.0, self._interp(self.yaw_rate, theta))
        return p, v, yaw, yaw_rate

    def acceleration(self, theta) -> np.ndarray:
        """Plan acceleration at progress values theta (zero past the end)."""
        theta = np.asarray(theta, dtype=float)
        return np.where((theta >= self.t_end)[..., None], 0.0, self._interp(self.a, theta))

    def position(self, t) -> np.ndarray:
        return self._interp(self.p, np.asarray(t, dtype=float))

    def max_speed(self) -> float:
        return float(np.max(np.linalg.norm(self.v, axis=1)))


# -- analytic curves -----------------------------------------------------------


@dataclass
class NamedReference:
    name: str
    position: PiecewisePolynomial
    yaw: PiecewisePolynomial | None
    description: str


def _sampled(fun, duration: float, dt: float = 0.02) -> PiecewisePolynomial:
    """Cubic Hermite spline through an analytic curve and its derivative."""
    ts = np.arange(0.0, duration + 1e-9, dt)
    pts, vels = zip(*(fun(t) for t in ts))
    return PiecewisePolynomial.CubicHermite(ts, np.array(pts).T, np.array(vels).T)


def _smooth_speed_profile(duration: float, ramp: float):
    """Phase s(t) with s' rising smoothly 0 -> 1 over `ramp` s and falling back
    at the end (so curves start and stop at rest); returns s, s'."""

    def s_dot(t):
        def blend(x):
            x = min(max(x, 0.0), 1.0)
            return x * x * x * (10 - 15 * x + 6 * x * x)

        return blend(t / ramp) * blend((duration - t) / ramp)

    grid = np.linspace(0.0, duration, 4001)
    rates = np.array([s_dot(t) for t in grid])
    phase = np.concatenate([[0.0], np.cumsum(0.5 * (rates[1:] + rates[:-1]) * np.diff(grid))])
    return (lambda t: float(np.interp(t, grid, phase))), s_dot, float(phase[-1])


def _periodic_curve(name, curve, curve_dot, period_phase, speed_scale, duration, ramp, description, yaw_mode="tangent"):
    """A curve c(phi) flown with phi = omega * s(t), starting/ending at rest."""
    phase, phase_dot, total = _smooth_speed_profile(duration, ramp)
    omega = period_phase / total

    def fun(t):
        phi = omega * phase(t)
        return curve(phi), curve_dot(phi) * omega * phase_dot(t)

    position = _sampled(fun, duration)
    ts = np.arange(0.0, duration + 1e-9, 0.02)
    if yaw_mode == "tangent":
        yaws = []
        for t in ts:
            phi = omega * phase(t)
            d = curve_dot(phi)
            yaws.append(math.atan2(d[1], d[0]))
        yaw_values = np.unwrap(np.array(yaws))
    elif yaw_mode == "constant":
        yaw_values = np.zeros(len(ts))
    else:  # look at the centre
        yaw_values = np.unwrap(np.array([math.atan2(-curve(omega * phase(t))[1] + yaw_mode[1], -curve(omega * phase(t))[0] + yaw_mode[0]) for t in ts]))
    yaw = PiecewisePolynomial.CubicShapePreserving(ts, yaw_values.reshape(1, -1), zero_end_point_derivatives=True)
    return NamedReference(name, position, yaw, description)


def circle(radius=1.2, speed=1.5, center=(0.0, 0.0, 1.2), laps=1.5, ramp=1.5, look_at_center=False) -> NamedReference:
    c = np.asarray(center, float)
    period = 2 * math.pi * laps
    duration = radius * period / speed + ramp

    def curve(phi):
        return c + radius * np.array([math.cos(phi), math.sin(phi), 0.0])

    def curve_dot(phi):
        return radius * np.array([-math.sin(phi), math.cos(phi), 0.0])

    if look_at_center:
        return _periodic_curve("circle", curve, curve_dot, period, speed, duration, ramp,
                               f"circle r={radius} m at {speed} m/s cruise, camera on the centre", yaw_mode=(c[0], c[1]))
    return _periodic_curve("circle", curve, curve_dot, period, speed, duration, ramp,
                           f"circle r={radius} m at {speed} m/s cruise, yaw along the tangent")


def figure_eight(size=1.5, speed=1.35, center=(0.0, 0.0, 1.3), height_swing=0.3, ramp=1.5) -> NamedReference:
    c = np.asarray(center, float)

    def curve(phi):
        return c + np.array([size * math.sin(phi), 0.5 * size * math.sin(2 * phi), height_swing * math.sin(phi)])

    def curve_dot(phi):
        return np.array([size * math.cos(phi), size * math.cos(2 * phi), height_swing * math.cos(phi)])

    phis = np.linspace(0, 2 * math.pi, 2001)
    pts = np.array([curve(p) for p in phis])
    length = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    duration = length / speed + ramp
    return _periodic_curve("figure_eight", curve, curve_dot, 2 * math.pi, speed, duration, ramp,
                           f"figure-eight {size} m with {height_swing} m height swing, ~{speed} m/s, yaw along the tangent")


def lemniscate(a=1.6, speed=1.45, center=(0.0, 0.0, 1.4), ramp=1.5) -> NamedReference:
    """Lemniscate of Bernoulli; the camera keeps looking at the centre."""
    c = np.asarray(center, float)

    def curve(phi):
        d = 1 + math.sin(phi) ** 2
        return c + np.array([a * math.cos(phi) / d, a * math.sin(phi) * math.cos(phi) / d, 0.0])

    def curve_dot(phi, h=1e-6):
        return (curve(phi + h) - curve(phi - h)) / (2 * h)

    phis = np.linspace(0, 2 * math.pi, 2001)
    pts = np.array([curve(p) for p in phis])
    length = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    duration = length / speed + ramp
    return _periodic_curve("lemniscate", curve, curve_dot, 2 * math.pi, speed, duration, ramp,
                           f"lemniscate a={a} m at ~{speed} m/s, camera facing +x", yaw_mode="constant")


def helix_orbit(radius=1.0, speed=1.2, center=(0.0, 0.0, 0.8), climb=0.8, laps=1.25, ramp=1.5) -> NamedReference:
    """A climbing orbit around a subject with the camera kept on the subject."""
    c = np.asarray(center, float)
    period = 2 * math.pi * laps

    def curve(phi):
        return c + np.array([radius * math.cos(phi), radius * math.sin(phi), climb * phi / period])

    def curve_dot(phi):
        return np.array([-radius * math.sin(phi), radius * math.cos(phi), climb / period])

    duration = math.hypot(radius * period, climb) / speed + ramp
    return _periodic_curve("helix_orbit", curve, curve_dot, period, speed, duration, ramp,
                           f"orbit r={radius} m climbing {climb} m at ~{speed} m/s, camera on the centre",
                           yaw_mode=(c[0], c[1]))


def minimum_jerk(start=(-1.5, -1.0, 0.8), goal=(1.5, 1.0, 1.6), duration=3.5, yaw_start=0.0, yaw_goal=1.5) -> NamedReference:
    """Minimum-jerk point-to-point move (peak speed 1.875 * distance / duration)."""
    p0, p1 = np.asarray(start, float), np.asarray(goal, float)

    def fun(t):
        s = min(max(t / duration, 0.0), 1.0)
        b = 10 * s**3 - 15 * s**4 + 6 * s**5
        bd = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
        return p0 + (p1 - p0) * b, (p1 - p0) * bd

    position = _sampled(fun, duration)
    ts = np.arange(0.0, duration + 1e-9, 0.02)
    yaws = [yaw_start + (yaw_goal - yaw_start) * (10 * (t / duration) ** 3 - 15 * (t / duration) ** 4 + 6 * (t / duration) ** 5) for t in ts]
    yaw = PiecewisePolynomial.CubicShapePreserving(ts, np.array(yaws).reshape(1, -1), zero_end_point_derivatives=True)
    peak = 1.875 * np.linalg.norm(p1 - p0) / duration
    return NamedReference("min_jerk", position, yaw, f"minimum-jerk move {np.linalg.norm(p1-p0):.2f} m in {duration} s (peak {peak:.2f} m/s), yaw 0 -> {yaw_goal} rad")


def racing_ellipse(rx=6.0, ry=4.0, speed=8.0, center=(0.0, 0.0, 2.0), laps=1.5, ramp=2.0) -> NamedReference:
    """A fast racing curve for the CPC quadrotor: a banked ellipse with a
    height wave, ~8 m/s."""
    c = np.asarray(center, float)

    def curve(phi):
        return c + np.array([rx * math.cos(phi), ry * math.sin(phi), 0.6 * math.sin(2 * phi)])

    def curve_dot(phi):
        return np.array([-rx * math.sin(phi), ry * math.cos(phi), 1.2 * math.cos(2 * phi)])

    phis = np.linspace(0, 2 * math.pi * laps, 4001)
    pts = np.array([curve(p) for p in phis])
    length = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    duration = length / speed + ramp
    return _periodic_curve("racing_ellipse", curve, curve_dot, 2 * math.pi * laps, speed, duration, ramp,
                           f"racing ellipse {2*rx}x{2*ry} m with 0.6 m height wave at ~{speed} m/s, yaw along the tangent")


def hover_reference(position=(0.0, 0.0, 1.0), yaw=0.0, duration=5.0) -> NamedReference:
    p = np.asarray(position, float).reshape(3, 1)
    pos = PiecewisePolynomial.FirstOrderHold([0.0, duration], np.hstack([p, p]))
    yaw_tr = PiecewisePolynomial.FirstOrderHold([0.0, duration], np.array([[yaw, yaw]]))
    return NamedReference("hover", pos, yaw_tr, f"hover at {tuple(p.ravel())}")


def time_scaled(ref: NamedReference, factor: float) -> NamedReference:
    """The same path flown `factor` times faster."""
    pos = ref.position.Clone()
    pos.ScaleTime(1.0 / factor)
    yaw = None
    if ref.yaw is not None:
        yaw = ref.yaw.Clone()
        yaw.ScaleTime(1.0 / factor)
    return NamedReference(f"{ref.name}_x{factor:g}", pos, yaw, f"{ref.description}, {factor}x faster")
