"""Heading and camera pitch along a flight of shots.

Each piece of the position trajectory has a heading mode:

- ("spline",): the transitions between shots, a C2 cubic yaw spline
  through the yaws of the waypoints passed, clamped (zero yaw rate) at the
  rest points where a run of transition pieces meets a shot;
- ("const", yaw): a fixed heading (holds, straight moves along the view);
- ("ramp", a, b): a quintic smoothstep from a to b (a pan, or a turn on the
  spot), zero rate and acceleration at both ends;
- ("poi", subject): the heading from the position to the subject,
  atan2 of the horizontal offset, computed from the position trajectory
  itself (with its exact rate and acceleration), so that an orbit's heading
  cannot drift off the subject between knots.

Consecutive segments join continuously in yaw; shots start and end at rest,
where the locked heading's rate is zero, so yaw rate is continuous too.
The camera pitch (a gimbal) is constant on a shot's pieces and moves by a
smoothstep across the transition between two shots.
"""

from __future__ import annotations

import math

import numpy as np

from acdc_drake.planning.yaw import YawSpline


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _near(value: float, ref: float | None) -> float:
    """value shifted by a multiple of 2 pi to lie within pi of ref."""
    return value if ref is None else ref + float(_wrap(value - ref))


def smoothstep(sigma):
    """Quintic smoothstep h(sigma) and its first two derivatives in sigma."""
    s = np.clip(sigma, 0.0, 1.0)
    h = s**3 * (10 - 15 * s + 6 * s * s)
    dh = 30 * s * s * (1 - s) ** 2
    ddh = 60 * s * (1 - s) * (1 - 2 * s)
    return h, dh, ddh


def poi_heading_derivatives(p, v, a, subject):
    """Raw (wrapped) heading to `subject` from positions p with velocities v
    and accelerations a, and its first two time derivatives."""
    d = np.asarray(subject, float)[None, :2] - p[:, :2]
    dd, ddd = -v[:, :2], -a[:, :2]
    rho2 = np.maximum(np.sum(d * d, axis=1), 1e-12)
    num = d[:, 0] * dd[:, 1] - d[:, 1] * dd[:, 0]
    dnum = d[:, 0] * ddd[:, 1] - d[:, 1] * ddd[:, 0]
    drho2 = 2 * np.sum(d * dd, axis=1)
    rate = num / rho2
    acc = (dnum * rho2 - num * drho2) / rho2**2
    return np.arctan2(d[:, 1], d[:, 0]), rate, acc


class _Segments:
    """Time segments [t0, t1] with an evaluator each; evaluate(t, order)."""

    def __init__(self):
        self.segments = []  # (t0, t1, fn(t, order) -> values)

    def add(self, t0, t1, fn):
        self.segments.append((float(t0), float(t1), fn))

    @property
    def duration(self) -> float:
        return self.segments[-1][1] if self.segments else 0.0

    def evaluate(self, t, order: int = 0) -> np.ndarray:
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        out = np.zeros(t.shape)
        done = np.zeros(t.shape, bool)
        for t0, t1, fn in self.segments:
            m = ~done & (t <= t1 + 1e-12)
            if m.any():
                out[m] = fn(t[m], order)
                done |= m
        return out

    def breakpoints(self) -> np.ndarray:
        return np.array([0.0] + [s[1] for s in self.segments])

    def hermite_times(self, rate_hz: float = 20.0) -> np.ndarray:
        """Sample times of the exported cubic Hermite form: rate_hz and every
        segment boundary."""
        T = self.duration
        t = np.union1d(np.linspace(0.0, T, max(2, int(math.ceil(T * rate_hz)) + 1)), self.breakpoints())
        return t[np.r_[True, np.diff(t) > 1e-6]]

    def to_piecewise_polynomial(self, rate_hz: float = 20.0):
        """Cubic Hermite PiecewisePolynomial through samples (value and rate)
        at rate_hz and at every segment boundary."""
        from pydrake.trajectories import PiecewisePolynomial

        t = self.hermite_times(rate_hz)
        return PiecewisePolynomial.CubicHermite(t, self.evaluate(t, 0)[None, :], self.evaluate(t, 1)[None, :])

    @property
    def times(self) -> np.ndarray:
        return self.hermite_times()

    def coefficients(self) -> np.ndarray:
        """(K, 4) monomial coefficients in local time of the cubic Hermite
        form (what to_piecewise_polynomial returns), as YawSpline gives."""
        t = self.hermite_times()
        y, d = self.evaluate(t, 0), self.evaluate(t, 1)
        h = np.diff(t)
        dy = np.diff(y)
        c2 = (3 * dy / h - 2 * d[:-1] - d[1:]) / h
        c3 = (d[:-1] + d[1:] - 2 * dy / h) / h**2
        return np.column_stack([y[:-1], d[:-1], c2, c3])

    def peak_rate(self) -> float:
        t = np.linspace(0.0, self.duration, max(2, int(self.duration * 1000) + 1))
        return float(np.abs(self.evaluate(t, 1)).max())


class HeadingProfile(_Segments):
    """Yaw along a PiecewiseHermite position trajectory (see module doc).

    modes[k] is piece k's mode; yaw_knots maps knot indices to the yaw the
    spline passes there (transition runs need a value at each end, taken
    from the neighbouring shot piece when not given)."""

    def __init__(self, traj, modes: list, yaw_knots: dict):
        super().__init__()
        self.traj, self.modes, self.yaw_knots = traj, list(modes), dict(yaw_knots)
        breaks = traj.breaks
        K = len(modes)
        current = None
        k = 0
        while k < K:
            mode = modes[k]
            if mode[0] == "spline":
                j = k
                while j < K and modes[j][0] == "spline":
                    j += 1
                knots = sorted(i for i in self.yaw_knots if k <= i <= j)
                values = {i: self.yaw_knots[i] for i in knots}
                if k not in values:
                    values[k] = current if current is not None else self._explicit_start(j)
                if j not in values:
                    values[j] = self._explicit_start(j) if j < K else values[max(values)]
                knots = sorted(values)
                unwrapped = []
                for i in knots:
                    unwrapped.append(_near(values[i], unwrapped[-1] if unwrapped else current))
                spline = YawSpline(breaks[knots], np.array(unwrapped))
                self.add(breaks[k], breaks[j], lambda t, o, sp=spline: sp.evaluate(t, o))
                current = unwrapped[-1]
                k = j
                continue
            t0, t1 = breaks[k], breaks[k + 1]
            if mode[0] == "const":
                v = _near(mode[1], current)
                self.add(t0, t1, lambda t, o, v=v: np.full(t.shape, v) if o == 0 else np.zeros(t.shape))
                current = v
            elif mode[0] == "ramp":
                a = _near(mode[1], current)
                b = a + (mode[2] - mode[1])
                self.add(t0, t1, self._ramp(t0, t1, a, b))
                current = b
            elif mode[0] == "poi":
                fn, current = self._poi(t0, t1, np.asarray(mode[1], float), current)
                self.add(t0, t1, fn)
            else:
                raise ValueError(f"unknown heading mode {mode[0]!r}")
            k += 1

    def _explicit_start(self, k: int) -> float:
        mode = self.modes[k]
        if mode[0] in ("const", "ramp"):
            return float(mode[1])
        p = self.traj.knots[k, 0]
        return math.atan2(mode[1][1] - p[1], mode[1][0] - p[0])

    @staticmethod
    def _ramp(t0, t1, a, b):
        T = max(t1 - t0, 1e-9)

        def fn(t, order):
            h = smoothstep((t - t0) / T)[order]
            return (a if order == 0 else 0.0) + (b - a) * h / T**order

        return fn

    def _poi(self, t0, t1, s, current):
        tt = np.linspace(t0, t1, max(2, int((t1 - t0) * 200) + 1))
        raw = poi_heading_derivatives(self.traj.evaluate(tt, 0), self.traj.evaluate(tt, 1),
                                      self.traj.evaluate(tt, 2), s)[0]
        table = np.unwrap(raw)
        table += _near(table[0], current) - table[0]

        def fn(t, order):
            vals = poi_heading_derivatives(self.traj.evaluate(t, 0), self.traj.evaluate(t, 1),
                                           self.traj.evaluate(t, 2), s)
            if order == 0:
                base = np.interp(t, tt, table)
                return base + _wrap(vals[0] - base)
            return vals[order]

        return fn, float(table[-1])

    def piece_peak_rates(self, rate_hz: float = 1000.0) -> np.ndarray:
        """Largest |yaw rate| on each piece of the position trajectory."""
        breaks = self.traj.breaks
        out = np.zeros(len(breaks) - 1)
        t = np.linspace(0.0, breaks[-1], max(2, int(breaks[-1] * rate_hz) + 1))
        rate = np.abs(self.evaluate(t, 1))
        k = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, len(out) - 1)
        np.maximum.at(out, k, rate)
        return out


class PitchProfile(_Segments):
    """Camera pitch: constant on shot pieces, a smoothstep across each run
    of transition pieces (None in `piece_pitch`) between the shots' values."""

    def __init__(self, traj, piece_pitch: list, initial: float = 0.0):
        super().__init__()
        breaks = traj.breaks
        K = len(piece_pitch)
        current = float(initial)
        k = 0
        while k < K:
            if piece_pitch[k] is None:
                j = k
                while j < K and piece_pitch[j] is None:
                    j += 1
                target = piece_pitch[j] if j < K else current
                self.add(breaks[k], breaks[j], HeadingProfile._ramp(breaks[k], breaks[j], current, target))
                current = target
                k = j
                continue
            v = float(piece_pitch[k])
            self.add(breaks[k], breaks[k + 1], lambda t, o, v=v: np.full(t.shape, v) if o == 0 else np.zeros(t.shape))
            current = v
            k += 1
