"""Time-optimal traversal of a sequence of convex sets (one Drake
MathematicalProgram, IPOPT by default).

Decision variables: the knot states (position, velocity, acceleration,
jerk) of a C3 chain of degree-7 Hermite pieces (see `polynomial.py`) and
the piece durations.  Cost: total time, plus an optional jerk-integral
weight.  Constraints:

- knot 0 at the start at rest, the last knot at the end at rest;
- knots in their crossing sets (gate polygons, tolerance balls, tunnel
  prisms, corridor-box intersections);
- each piece's Bezier control points inside its region (a corridor box or
  a tunnel prism), hence the whole piece inside it;
- at dense samples of every piece (both ends included: snap, hence the
  rotor thrusts, jumps at the knots), through differential flatness: each
  rotor thrust in [min, max], |w_x|, |w_y|, |w_z| within their limits,
  speed, acceleration and tilt limits.

The dynamic constraint is one vectorised evaluator over all samples.  Its
Jacobian is exact: the flatness map is differentiated per sample by the
complex-step method and chained with the (analytic) derivatives of the
samples with respect to the knots and durations; the evaluator declares its
sparsity so IPOPT sees a banded Jacobian.

The warm start is convex: for a fixed time allocation, a minimum-snap QP
under the same linear set constraints (balls replaced by inscribed cubes)
solved with Drake's default QP solver; the allocation is slowed down until
the QP solution meets every dynamic limit, so the nonlinear solve starts
feasible.

When the solver stops at its iteration cap, the feasible point of lowest
cost it evaluated (`FeasibleIterateTracker`) is a candidate next to its last
iterate (and replaces it if the last iterate breaks a constraint); both go
through the same 1 kHz check and slow-down, and the faster wins.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.solvers import IpoptSolver, MathematicalProgram, SnoptSolver, SolverOptions, Solve

from acdc_drake.core.errors import AcdcInputError, AcdcSolverError
from acdc_drake.planning.config import SolverConfig
from acdc_drake.planning.polynomial import (
    HERMITE_TO_BEZIER,
    KNOT_ORDERS,
    PiecewiseHermite,
    basis_derivatives,
    basis_gram,
)
from acdc_drake.core.vehicle import QuadrotorModel
from acdc_drake.planning.quadrotor import (
    fixed_heading_inputs,
    flat_to_inputs,
    transport_bounds,
    transported_frame_inputs,
)
from acdc_drake.planning.sets import Ball, HPolytope

log = logging.getLogger(__name__)


@dataclass
class DynamicLimits:
    """Hard limits.  Values <= 0 disable speed, acceleration and tilt."""

    thrust_min_N: float
    thrust_max_N: float
    body_rate_xy: float
    body_rate_z: float
    speed_max: float = 0.0
    acc_max: float = 0.0
    tilt_max_deg: float = 0.0


@dataclass
class TraversalProblem:
    """start -> knot sets -> end, at rest at both ends.

    knot_sets[i] lists the sets knot i must lie in (knots 0 and K are
    fixed to start / end); piece_regions[k] is the polytope piece k must
    stay in (or None); knot_guess (K+1, 3) seeds the warm start.
    """

    start: np.ndarray
    end: np.ndarray
    knot_sets: list
    piece_regions: list
    knot_guess: np.ndarray
    yaw: float = 0.0  # yaw held during the optimisation
    chart: str = "zxy"  # attitude chart the yaw refers to (see quadrotor.flat_to_inputs)
    min_durations: np.ndarray | None = None  # per-piece lower bounds (s)
    # (piece indices, seconds): the pieces together last at least that long
    # (used to keep the yaw rate within its limit between waypoints).
    leg_min_durations: list = field(default_factory=list)
    # Interior knots where the flight is at rest (velocity, acceleration and
    # jerk zero): the ends of holds and of shots.
    rest_knots: list = field(default_factory=list)
    # Per-piece speed and acceleration limits (pace), on top of the global
    # ones; None or values <= 0 leave a piece at the global limit.
    piece_speed_max: np.ndarray | None = None
    piece_acc_max: np.ndarray | None = None

    @property
    def num_pieces(self) -> int:
        return len(self.piece_regions)

    def caps(self, global_speed: float, global_acc: float) -> tuple[np.ndarray, np.ndarray]:
        """Effective per-piece (speed, acceleration) limits, 0 = none."""
        return (_combine_caps(global_speed, self.piece_speed_max, self.num_pieces),
                _combine_caps(global_acc, self.piece_acc_max, self.num_pieces))


def _combine_caps(global_cap: float, piece_caps, K: int) -> np.ndarray:
    out = np.full(K, global_cap if global_cap > 0 else np.inf)
    if piece_caps is not None:
        pc = np.asarray(piece_caps, float)
        out = np.where(pc > 0, np.minimum(out, pc), out)
    return np.where(np.isfinite(out), out, 0.0)


def knot_caps(piece_caps: np.ndarray) -> np.ndarray:
    """Per knot, the tighter limit of the pieces on either side (0 = none)."""
    c = np.where(piece_caps > 0, piece_caps, np.inf)
    k = np.minimum(np.r_[c, np.inf], np.r_[np.inf, c])
    return np.where(np.isfinite(k), k, 0.0)


@dataclass
class TraversalResult:
    trajectory: PiecewiseHermite
    solve_s: float
    optimal: bool  # the nonlinear solve succeeded (else: feasible warm start)
    status: str
    max_violation_ratio: float  # at check_rate_hz, over the hard limits
    warm_start_duration: float
    attempts: list = field(default_factory=list)
    solve_cpu_s: float = 0.0  # CPU time of this process during the solve


_COMPLEX_STEP = 1e-30
# Smallest thrust / mass (m/s^2) in the non-spinning chart: keeps the thrust
# direction defined (it is undefined in free fall).
MIN_COLLECTIVE_ACC = 1.0
# Largest violation (m) of a crossing set or piece region a solution may
# have (IPOPT is asked for SolverConfig.constraint_tolerance, below it).
SET_RESIDUAL_M = 1e-6


def piece_sample_points(samples_per_piece: int) -> np.ndarray:
    """Normalised times in [0, 1] at which a piece's dynamic limits are
    constrained.  Both ends are included: the trajectory is C3, so snap
    (hence angular acceleration and the rotor thrusts) jumps at every knot,
    and the two sides of a knot are different constraints."""
    return np.linspace(0.0, 1.0, max(2, samples_per_piece))


class DynamicsEvaluator:
    """Flatness outputs at fixed normalised sample times of every piece,
    with exact Jacobians with respect to (knots, durations)."""

    def __init__(self, model: QuadrotorModel, limits: DynamicLimits, num_pieces: int,
                 samples_per_piece: int, yaw: float, margin: float, chart: str = "zxy",
                 flatness: bool = True, x_ref: np.ndarray | None = None, speed_caps=None, acc_caps=None):
        self.model, self.limits, self.K, self.S = model, limits, num_pieces, samples_per_piece
        speed_caps = _combine_caps(limits.speed_max, speed_caps, num_pieces)
        acc_caps = _combine_caps(limits.acc_max, acc_caps, num_pieces)
        self.yaw, self.chart, self.flatness = yaw, chart, flatness
        self.x_ref = x_ref  # (K, S, 3) body x per sample, non-spinning chart only
        self.sigma = piece_sample_points(samples_per_piece)
        # Basis derivatives of orders 1..4 at the samples: (4, S, 8).
        self.H = np.stack([basis_derivatives(self.sigma, m) for m in range(1, 5)])
        lo, hi = [], []
        shrink = 1.0 - margin
        mid = 0.5 * (limits.thrust_min_N + limits.thrust_max_N)
        half = 0.5 * (limits.thrust_max_N - limits.thrust_min_N) * shrink
        if not flatness:
            # Rotor thrusts and body rates left out (screened as far from
            # their limits); the 1 kHz check still decides.
            self.outputs = []
        elif chart == "transport" and x_ref is not None:
            # Exact for the heading history of the previous solution.
            self.outputs = ["f1", "f2", "f3", "f4", "wx", "wy", "collective_acc"]
            lo += [mid - half] * 4 + [-limits.body_rate_xy * shrink] * 2 + [MIN_COLLECTIVE_ACC]
            hi += [mid + half] * 4 + [limits.body_rate_xy * shrink] * 2 + [np.inf]
        elif chart == "transport":
            # Sufficient conditions for the non-spinning frame (see
            # quadrotor.transport_bounds); w_z = 0 by construction.
            # rotor_lower >= m * MIN_COLLECTIVE_ACC * B[0, 0] also keeps the
            # collective acceleration >= MIN_COLLECTIVE_ACC (the torque term is
            # >= 0), which saves a row per sample.
            lowest = max(mid - half, model.mass_kg * MIN_COLLECTIVE_ACC * float(np.linalg.inv(model.allocation())[0, 0]))
            self.outputs = ["rotor_upper", "rotor_lower", "rate_xy2"]
            lo += [-np.inf, lowest, -np.inf]
            hi += [mid + half, np.inf, (limits.body_rate_xy * shrink) ** 2]
        else:
            lo += [mid - half] * 4
            hi += [mid + half] * 4
            lo += [-limits.body_rate_xy * shrink] * 2 + [-limits.body_rate_z * shrink]
            hi += [limits.body_rate_xy * shrink] * 2 + [limits.body_rate_z * shrink]
            self.outputs = ["f1", "f2", "f3", "f4", "wx", "wy", "wz"]
        per_piece = {}  # output column -> per-piece upper bound
        if np.any(speed_caps > 0):
            per_piece[len(self.outputs)] = np.where(speed_caps > 0, (speed_caps * shrink) ** 2, np.inf)
            self.outputs.append("speed2")
            lo.append(-np.inf)
            hi.append(np.inf)
        if np.any(acc_caps > 0):
            per_piece[len(self.outputs)] = np.where(acc_caps > 0, (acc_caps * shrink) ** 2, np.inf)
            self.outputs.append("acc2")
            lo.append(-np.inf)
            hi.append(np.inf)
        if 0 < limits.tilt_max_deg < 180:
            self.outputs.append("cos_tilt")
            lo.append(np.cos(np.deg2rad(limits.tilt_max_deg * shrink)))
            hi.append(np.inf)
        self.O = len(self.outputs)
        lower = np.tile(np.array(lo, float), (self.K, self.S, 1))
        upper = np.tile(np.array(hi, float), (self.K, self.S, 1))
        for col, bound in per_piece.items():
            upper[:, :, col] = bound[:, None]
        self.lower = lower.reshape(-1)
        self.upper = upper.reshape(-1)

    @property
    def num_rows(self) -> int:
        return self.K * self.S * self.O

    def sparsity(self) -> list[tuple[int, int]]:
        n_knot = 12 * (self.K + 1)
        pattern = []
        for k in range(self.K):
            cols = list(range(12 * k, 12 * k + 24)) + [n_knot + k]
            for row in range(k * self.S * self.O, (k + 1) * self.S * self.O):
                pattern.extend((row, c) for c in cols)
        return pattern

    def _outputs(self, D):
        """D: (..., 4, 3) velocity, acceleration, jerk, snap -> (..., O)."""
        shape = D.shape[:-2]
        if not self.flatness:
            cols, first_optional = [], 0
        elif self.chart == "transport" and self.x_ref is not None:
            r = fixed_heading_inputs(self.model, D[..., 1, :], D[..., 2, :], D[..., 3, :], self.x_ref)
            cols = ([r["rotor_thrusts"][..., i] for i in range(4)] + [r["body_rates"][..., i] for i in range(2)]
                    + [r["collective_acc"]])
            first_optional = 7
        elif self.chart == "transport":
            r = transport_bounds(self.model, D[..., 1, :], D[..., 2, :], D[..., 3, :])
            cols = [r["rotor_upper"], r["rotor_lower"], r["rate_xy2"]]
            first_optional = 3
        else:
            yaw = np.full(shape, self.yaw)
            zero = np.zeros(shape)
            r = flat_to_inputs(self.model, D[..., 1, :], D[..., 2, :], D[..., 3, :], yaw, zero, zero, self.chart)
            cols = [r["rotor_thrusts"][..., i] for i in range(4)] + [r["body_rates"][..., i] for i in range(3)]
            first_optional = 7
        for name in self.outputs[first_optional:]:
            if name == "speed2":
                cols.append(np.sum(D[..., 0, :] ** 2, axis=-1))
            elif name == "acc2":
                cols.append(np.sum(D[..., 1, :] ** 2, axis=-1))
            elif name == "cos_tilt":
                f = D[..., 1, :] + np.array([0.0, 0.0, self.model.gravity])
                cols.append(f[..., 2] / np.sqrt(np.sum(f * f, axis=-1)))
        return np.stack(cols, axis=-1)

    def evaluate(self, knots: np.ndarray, durations: np.ndarray, jacobian: bool):
        K, S, O = self.K, self.S, self.O
        Xp = np.concatenate([knots[:-1], knots[1:]], axis=1)  # (K, 8, 3)
        T = durations
        # W[m, k, s, r] = H_m[s, r] * T_k^(k_r - m), m = 1..4
        orders = np.arange(1, 5)
        pw = T[None, :, None] ** (KNOT_ORDERS[None, None, :] - orders[:, None, None])  # (4, K, 8)
        W = self.H[:, None, :, :] * pw[:, :, None, :]  # (4, K, S, 8)
        D = np.einsum("mksr,krc->ksmc", W, Xp)  # (K, S, 4, 3)
        if not jacobian:
            return self._outputs(D).reshape(-1), None
        # Complex step in all 12 (order, coordinate) directions at once.
        E = np.eye(12).reshape(12, 1, 1, 4, 3)
        Dc = D[None].astype(complex) + 1j * _COMPLEX_STEP * E
        out = self._outputs(Dc)  # (12, K, S, O)
        value = out[0].real.reshape(-1)
        G = (out.imag / _COMPLEX_STEP).transpose(1, 2, 3, 0).reshape(K, S, O, 4, 3)
        J_X = np.einsum("ksomc,mksr->ksorc", G, W)  # (K, S, O, 8, 3)
        # dD/dT[m, k, s, c] = sum_r H_m[s,r] (k_r - m) T^(k_r - m - 1) X[k, r, c]
        dpw = (KNOT_ORDERS[None, None, :] - orders[:, None, None]) * T[None, :, None] ** (
            KNOT_ORDERS[None, None, :] - orders[:, None, None] - 1
        )
        dW = self.H[:, None, :, :] * dpw[:, :, None, :]
        dD = np.einsum("mksr,krc->ksmc", dW, Xp)
        J_T = np.einsum("ksomc,ksmc->kso", G, dD)
        n_knot = 12 * (K + 1)
        J = np.zeros((K, S * O, n_knot + K))
        blocks = J_X.reshape(K, S * O, 24)
        for k in range(K):
            J[k, :, 12 * k: 12 * k + 24] = blocks[k]
            J[k, :, n_knot + k] = J_T[k].reshape(-1)
        return value, J.reshape(K * S * O, n_knot + K)


class RegionEvaluator:
    """A_k b_{k,i} <= h_k for the Bezier control points of constrained pieces."""

    def __init__(self, regions: list):
        self.K = len(regions)
        self.pieces = [k for k, r in enumerate(regions) if r is not None]
        F = max((len(regions[k].b) for k in self.pieces), default=0)
        self.F = F
        self.A = np.zeros((len(self.pieces), F, 3))
        self.h = np.ones((len(self.pieces), F))
        for n, k in enumerate(self.pieces):
            reg = regions[k]
            self.A[n, : len(reg.b)] = reg.A
            self.h[n, : len(reg.b)] = reg.b
        self.upper = np.repeat(self.h[:, None, :], 8, axis=1).reshape(-1)
        self.lower = np.full_like(self.upper, -np.inf)

    @property
    def num_rows(self) -> int:
        return len(self.pieces) * 8 * self.F

    def sparsity(self):
        n_knot = 12 * (self.K + 1)
        pattern = []
        rows_per = 8 * self.F
        for n, k in enumerate(self.pieces):
            cols = list(range(12 * k, 12 * k + 24)) + [n_knot + k]
            for row in range(n * rows_per, (n + 1) * rows_per):
                pattern.extend((row, c) for c in cols)
        return pattern

    def evaluate(self, knots, durations, jacobian: bool):
        idx = np.array(self.pieces)
        Xp = np.concatenate([knots[idx], knots[idx + 1]], axis=1)  # (P, 8, 3)
        T = durations[idx]
        scale = T[:, None] ** KNOT_ORDERS[None, :]  # (P, 8)
        Bz = HERMITE_TO_BEZIER[None] * scale[:, None, :]  # (P, 8 ctrl, 8 data)
        b = np.einsum("pir,prc->pic", Bz, Xp)
        val = np.einsum("pfc,pic->pif", self.A, b).reshape(-1)
        if not jacobian:
            return val, None
        P = len(idx)
        n_knot = 12 * (self.K + 1)
        # d val[p,i,f] / d X[p,r,c] = A[p,f,c] * Bz[p,i,r]
        J_X = np.einsum("pfc,pir->pifrc", self.A, Bz)
        dscale = KNOT_ORDERS[None, :] * T[:, None] ** np.maximum(KNOT_ORDERS[None, :] - 1, 0)
        dBz = HERMITE_TO_BEZIER[None] * dscale[:, None, :]
        J_T = np.einsum("pfc,pir,prc->pif", self.A, dBz, Xp)
        J = np.zeros((P, 8 * self.F, n_knot + self.K))
        for n, k in enumerate(idx):
            J[n, :, 12 * k: 12 * k + 24] = J_X[n].reshape(8 * self.F, 24)
            J[n, :, n_knot + k] = J_T[n].reshape(-1)
        return val, J.reshape(P * 8 * self.F, n_knot + self.K)


class FeasibleIterateTracker:
    """Keeps the point of lowest cost (the lap time, plus the smoothness term
    if any) that the nonlinear solver evaluated and that satisfies every
    constraint of the program (dynamic limits at the samples, piece regions,
    crossing sets, time bounds).  An interior-point solve stopped at its
    iteration cap returns its last iterate, which may be infeasible or worse
    than one it passed earlier; this one is offered next to it."""

    def __init__(self, planner, problem, dyn, regions, K, scale, tmin, tmax, tolerance, objective=None):
        self.planner, self.problem, self.dyn, self.regions = planner, problem, dyn, regions
        self.K, self.scale, self.tmin, self.tmax, self.tol = K, scale, tmin, tmax, tolerance
        # The program's cost of the scaled decision vector (default: the total time).
        self.objective = objective or (lambda x: float(np.sum(x[12 * (K + 1):])))
        self.best_objective = np.inf
        self.best = None  # PiecewiseHermite

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        n_knot = 12 * (self.K + 1)
        T = x[n_knot:]
        value = self.objective(x)
        if not value < self.best_objective or np.any(T < self.tmin - self.tol) or np.any(T > self.tmax + self.tol):
            return
        for pieces, seconds in self.problem.leg_min_durations:
            if T[list(pieces)].sum() < seconds - self.tol:
                return
        knots = (x[:n_knot] * self.scale).reshape(self.K + 1, 4, 3)
        if not np.all(np.isfinite(knots)):
            return
        if self.dyn.num_rows:
            v = self.dyn.evaluate(knots, T, False)[0]
            if np.any(v > self.dyn.upper + self.tol) or np.any(v < self.dyn.lower - self.tol):
                return
        traj = PiecewiseHermite(knots.copy(), T.copy())
        if self.planner._set_residual(traj, self.problem) > SET_RESIDUAL_M:
            return
        if not self.planner._boundary_holds(traj, self.problem) or not self.planner._knot_bounds_hold(traj, self.problem):
            return
        self.best_objective, self.best = value, traj


def _as_drake_function(evaluate, K, scale):
    """Wrap evaluate(knots, durations, jacobian) as a Drake constraint function
    of the scaled decision vector [knots / scale, durations]."""
    n_knot = 12 * (K + 1)

    def split(x):
        return (x[:n_knot] * scale).reshape(K + 1, 4, 3), x[n_knot:]

    col_scale = np.concatenate([scale, np.ones(K)])

    def function(x):
        if x.dtype == object:
            xv = ExtractValue(x).reshape(-1)
            value, J = evaluate(*split(xv), True)
            J = J * col_scale[None, :]
            dx = ExtractGradient(x)
            if dx.shape[0] == dx.shape[1] and np.array_equal(dx, np.eye(dx.shape[0])):
                return InitializeAutoDiff(value, J)
            return InitializeAutoDiff(value, J @ dx)
        return evaluate(*split(np.asarray(x, dtype=float)), False)[0]

    return function


def _jerk_cost_function(K, weight, scale):
    Q = basis_gram(3)
    n_knot = 12 * (K + 1)
    e = KNOT_ORDERS[:, None] + KNOT_ORDERS[None, :] - 5  # T exponent of each Q entry

    def value_and_grad(x):
        X = (x[:n_knot] * scale).reshape(K + 1, 4, 3)
        T = x[n_knot:]
        Xp = np.concatenate([X[:-1], X[1:]], axis=1)  # (K, 8, 3)
        Tp = T[:, None, None] ** e[None]  # (K, 8, 8)
        M = Q[None] * Tp
        cost = weight * np.einsum("krc,krs,ksc->", Xp, M, Xp)
        gX = 2 * weight * np.einsum("krs,ksc->krc", M, Xp)
        dM = Q[None] * e[None] * T[:, None, None] ** (e[None] - 1)
        gT = weight * np.einsum("krc,krs,ksc->k", Xp, dM, Xp)
        grad = np.zeros_like(x)
        g = grad[:n_knot].reshape(K + 1, 4, 3)
        g[:-1] += gX[:, :4]
        g[1:] += gX[:, 4:]
        grad[:n_knot] *= scale
        grad[n_knot:] = gT
        return cost, grad

    def function(x):
        if x.dtype == object:
            xv = ExtractValue(x).reshape(-1)
            c, g = value_and_grad(xv)
            return InitializeAutoDiff(np.array([c]), g[None, :] @ ExtractGradient(x))[0, 0]
        return value_and_grad(np.asarray(x, dtype=float))[0]

    return function


def _time_scaled(traj: PiecewiseHermite, lam: float) -> PiecewiseHermite:
    """The same path flown lam times slower."""
    return PiecewiseHermite(traj.knots * (1.0 / lam) ** np.arange(4)[None, :, None], traj.durations * lam)


class TimeOptimalPlanner:
    def __init__(self, model: QuadrotorModel, limits: DynamicLimits, options: SolverConfig | None = None):
        self.model, self.limits = model, limits
        self.options = options or SolverConfig()
        self._check_cache = {}
        if self.options.solver not in ("ipopt", "snopt"):
            raise AcdcInputError(f"planning.solver.solver = {self.options.solver!r}: choose 'ipopt' or 'snopt'")
        scalings = ("none", "mc64", "auction", "matching", "ruiz")
        if self.options.linear_solver_scaling not in scalings:
            raise AcdcInputError(f"planning.solver.linear_solver_scaling = {self.options.linear_solver_scaling!r}: "
                                 f"choose one of {scalings}")
        self._check_hover_feasible()

    def _check_hover_feasible(self):
        hover = self.model.mass_kg * self.model.gravity / 4.0
        if not (self.limits.thrust_min_N < hover < self.limits.thrust_max_N):
            raise AcdcInputError(
                f"rotor thrust limits [{self.limits.thrust_min_N}, {self.limits.thrust_max_N}] N cannot hold "
                f"the {self.model.mass_kg} kg vehicle in hover (needs {hover:.3f} N per rotor): "
                "raise rotor_thrust_max_N or lower the mass"
            )

    # ----- problem pieces -----------------------------------------------
    def _validate(self, problem: TraversalProblem):
        K = problem.num_pieces
        if K < 1 or len(problem.knot_sets) != K + 1 or problem.knot_guess.shape != (K + 1, 3):
            raise ValueError("inconsistent TraversalProblem sizes")

    def _add_set_constraints(self, prog, p, sets, for_qp: bool):
        for s in sets:
            if isinstance(s, HPolytope):
                if len(s.b):
                    prog.AddLinearConstraint(s.A, np.full(len(s.b), -np.inf), s.b, p)
                if len(s.b_eq):
                    prog.AddLinearEqualityConstraint(s.A_eq, s.b_eq, p)
            elif isinstance(s, Ball):
                if for_qp:
                    h = s.radius / np.sqrt(3.0)
                    prog.AddBoundingBoxConstraint(s.center - h, s.center + h, p)
                else:
                    # |p - c|^2 <= r^2
                    prog.AddQuadraticConstraint(2 * np.eye(3), -2 * s.center, -np.inf,
                                                s.radius**2 - s.center @ s.center, p)
            else:
                raise TypeError(f"unsupported set {type(s)}")

    def _boundary(self, prog, X, problem):
        K = problem.num_pieces
        prog.AddBoundingBoxConstraint(problem.start, problem.start, X[0, 0])
        prog.AddBoundingBoxConstraint(problem.end, problem.end, X[K, 0])
        for d in (1, 2, 3):
            for i in [0, K] + [i for i in problem.rest_knots if 0 < i < K]:
                prog.AddBoundingBoxConstraint(np.zeros(3), np.zeros(3), X[i, d])

    def _boundary_holds(self, traj: PiecewiseHermite, problem: TraversalProblem) -> bool:
        rest = np.zeros((3, 3))
        return bool(np.allclose(traj.knots[0, 0], problem.start, atol=SET_RESIDUAL_M, rtol=0)
                    and np.allclose(traj.knots[-1, 0], problem.end, atol=SET_RESIDUAL_M, rtol=0)
                    and np.allclose(traj.knots[0, 1:], rest, atol=SET_RESIDUAL_M, rtol=0)
                    and np.allclose(traj.knots[-1, 1:], rest, atol=SET_RESIDUAL_M, rtol=0))

    def _knot_bounds_hold(self, traj: PiecewiseHermite, problem: TraversalProblem) -> bool:
        ok = True
        for order, caps in zip((1, 2), problem.caps(self.limits.speed_max, self.limits.acc_max)):
            kc = knot_caps(caps)
            limited = kc > 0
            if np.any(limited):
                ok &= bool(np.all(np.abs(traj.knots[limited, order]).max(axis=1) <= kc[limited] * (1 + 1e-9)))
        rest = [i for i in problem.rest_knots if 0 < i < problem.num_pieces]
        if rest:
            ok &= bool(np.abs(traj.knots[rest, 1:]).max() <= SET_RESIDUAL_M)
        return ok

    def warm_start_qp(self, problem: TraversalProblem, durations: np.ndarray) -> np.ndarray:
        """Minimum-snap knots for fixed durations (a convex QP)."""
        K = problem.num_pieces
        prog = MathematicalProgram()
        x = prog.NewContinuousVariables(12 * (K + 1), "knot")
        X = x.reshape(K + 1, 4, 3)
        self._boundary(prog, X, problem)
        for i in range(1, K):
            self._add_set_constraints(prog, X[i, 0], problem.knot_sets[i], for_qp=True)
        Qs = basis_gram(4)
        H = np.zeros((12 * (K + 1), 12 * (K + 1)))
        for k in range(K):
            T = durations[k]
            D = T ** KNOT_ORDERS.astype(float)
            Mk = (D[:, None] * Qs * D[None, :]) / T**7
            blk = np.kron(Mk, np.eye(3))  # layout: (datum r, coordinate c)
            H[12 * k: 12 * k + 24, 12 * k: 12 * k + 24] += blk
            reg = problem.piece_regions[k]
            if reg is not None:
                Bz = HERMITE_TO_BEZIER * D[None, :]  # (8 ctrl, 8 data)
                # rows: (ctrl i, face f); cols: (datum r, coord c)
                Arow = np.einsum("ir,fc->ifrc", Bz, reg.A).reshape(8 * len(reg.b), 24)
                prog.AddLinearConstraint(Arow, np.full(8 * len(reg.b), -np.inf), np.tile(reg.b, 8),
                                         x[12 * k: 12 * k + 24])
        scale = max(np.abs(H).max(), 1e-12)
        prog.AddQuadraticCost(H / scale + 1e-9 * np.eye(len(x)), np.zeros(len(x)), x, is_convex=True)
        guess = np.zeros((K + 1, 4, 3))
        guess[:, 0] = problem.knot_guess
        prog.SetInitialGuess(x, guess.reshape(-1))
        result = Solve(prog)
        if not result.is_success():
            raise AcdcSolverError(
                "the warm-start QP has no solution: the crossing sets / corridor boxes admit no "
                f"trajectory ({result.get_solution_result()}); check that consecutive sets overlap"
            )
        return result.GetSolution(x).reshape(K + 1, 4, 3)

    def _dense_check(self, traj: PiecewiseHermite, problem: TraversalProblem, exact: bool = False,
                     rate_hz: float | None = None) -> float:
        """Largest limit violation at the check rate (0 when feasible).  For the
        non-spinning chart the fast check uses its sufficient bounds."""
        from acdc_drake.planning.checks import evaluate_limits

        chart = problem.chart
        if chart == "transport" and not exact:
            chart = "transport_bounds"
        rate = rate_hz or self.options.check_rate_hz
        # The searches and the final report check the same trajectory more
        # than once (a 1 kHz check of a minute-long tour costs ~0.1 s).
        speed_caps, acc_caps = self._pace_caps(problem)
        key = (traj.knots.tobytes(), traj.durations.tobytes(), rate, chart, repr(problem.yaw),
               None if speed_caps is None else (speed_caps.tobytes(), acc_caps.tobytes()))
        if key not in self._check_cache:
            if len(self._check_cache) > 64:
                self._check_cache.clear()
            self._check_cache[key] = evaluate_limits(traj, self.model, self.limits, rate, yaw=problem.yaw,
                                                     chart=chart, piece_speed_max=speed_caps,
                                                     piece_acc_max=acc_caps)["violation_ratio"]
        return self._check_cache[key]

    def _pace_caps(self, problem: TraversalProblem):
        """Per-piece limits for the dense check, or (None, None) when every
        piece has the global ones."""
        if problem.piece_speed_max is None and problem.piece_acc_max is None:
            return None, None
        return problem.caps(self.limits.speed_max, self.limits.acc_max)

    def _smallest_feasible_scale(self, base, problem, lo, hi, precision) -> float:
        """Bisection for the fastest feasible uniform scale in [lo, hi] (hi
        feasible), searched at a coarse rate and confirmed at the check rate."""
        coarse = min(250.0, self.options.check_rate_hz)
        while hi / lo - 1.0 > precision:
            mid = np.sqrt(lo * hi)
            if self._dense_check(_time_scaled(base, mid), problem, rate_hz=coarse) == 0.0:
                hi = mid
            else:
                lo = mid
        for _ in range(200):
            if self._dense_check(_time_scaled(base, hi), problem) == 0.0:
                return hi
            hi *= 1.0 + precision
        raise AcdcSolverError("the time-scale search did not converge; this is a planner bug")

    def feasible_warm_start(self, problem: TraversalProblem) -> PiecewiseHermite:
        """A minimum-snap QP for a distance-proportional time allocation, then
        the fastest uniform time scaling of it that meets every limit (the
        minimum-snap solution of a uniformly scaled allocation is the scaled
        solution, so one QP suffices)."""
        dist = np.linalg.norm(np.diff(problem.knot_guess, axis=0), axis=1)
        # Time per piece: cruise, or accelerate-decelerate for short pieces.
        speed_caps, acc_caps = problem.caps(self.limits.speed_max, self.limits.acc_max)
        v = np.full(problem.num_pieces, self.options.warm_start_speed_mps)
        v = np.where(speed_caps > 0, np.minimum(v, speed_caps), v)
        T = dist / v
        T = np.where(acc_caps > 0, np.maximum(T, 2.0 * np.sqrt(dist / np.where(acc_caps > 0, acc_caps, 1.0))), T)
        T = np.maximum(T, 0.05)
        # Holds and turns on the spot (shot flights, which give per-piece
        # lower bounds) start at their bounds, and so do their legs' turns,
        # rather than slowing the whole flight down to meet them.
        if problem.min_durations is not None:
            T = np.maximum(T, problem.min_durations)
            for pieces, seconds in problem.leg_min_durations:
                total = T[list(pieces)].sum()
                if 0 < total < seconds:
                    T[list(pieces)] *= seconds / total
        knots = self.warm_start_qp(problem, T)
        base = PiecewiseHermite(knots, T)
        # Slowest scale the time bounds require.
        floor = self.options.min_piece_s / T.min()
        if problem.min_durations is not None:
            floor = max(floor, float(np.max(problem.min_durations / T)))
        for pieces, seconds in problem.leg_min_durations:
            floor = max(floor, seconds / T[pieces].sum())
        coarse = min(250.0, self.options.check_rate_hz)
        feasible = lambda lam: self._dense_check(_time_scaled(base, lam), problem, rate_hz=coarse) == 0.0  # noqa: E731
        hi = max(1.0, floor)
        while not feasible(hi):
            hi *= 2.0
            if hi > 1e4:
                raise AcdcSolverError(
                    "no feasible warm start: even a very slow minimum-snap trajectory breaks a limit; the "
                    "limits (rotor thrusts, body rates, speed, acceleration) are too tight for this vehicle"
                )
        lo = hi / 2.0
        while lo > floor and feasible(lo):
            hi, lo = lo, lo / 2.0
        lo = max(lo, floor)
        return _time_scaled(base, self._smallest_feasible_scale(base, problem, lo, hi, 0.01))

    # ----- the nonlinear program ------------------------------------------
    def heading_history(self, traj: PiecewiseHermite, samples: int) -> np.ndarray:
        """(K, S, 3) body x of the non-spinning frame of `traj` at the
        program's sample points (frame carried along at the check rate)."""
        from acdc_drake.planning.checks import sample_times

        t = sample_times(traj.duration, self.options.check_rate_hz)
        d = [traj.evaluate(t, m) for m in (2, 3, 4)]
        x = transported_frame_inputs(self.model, *d)["x_body"]
        sigma = piece_sample_points(samples)
        ts = traj.breaks[:-1, None] + sigma[None, :] * traj.durations[:, None]
        idx = np.clip(np.searchsorted(t, ts), 0, len(t) - 1)
        return x[idx]

    def _solve_nlp(self, problem, start: PiecewiseHermite, samples: int, margin: float, flatness: bool = True,
                   x_ref: np.ndarray | None = None):
        K = problem.num_pieces
        o = self.options
        # Scale the knot derivatives so that the decision variables are O(1):
        # the optimum flies faster than the warm start, so allow for it.
        peak = np.abs(start.knots).max(axis=(0, 2))
        datum_scale = np.array([1.0, 2.0 * peak[1], 4.0 * peak[2], 8.0 * peak[3]])
        datum_scale[1:] = np.maximum(datum_scale[1:], 0.1)
        scale = np.tile(np.repeat(datum_scale, 3), K + 1)
        prog = MathematicalProgram()
        x = prog.NewContinuousVariables(12 * (K + 1) + K, "z")
        X = x[: 12 * (K + 1)].reshape(K + 1, 4, 3)  # knots / datum_scale
        Tv = x[12 * (K + 1):]
        self._boundary(prog, X, problem)
        for i in range(1, K):
            self._add_set_constraints(prog, X[i, 0], problem.knot_sets[i], for_qp=False)
        tmin = np.full(K, o.min_piece_s)
        if problem.min_durations is not None:
            tmin = np.maximum(tmin, problem.min_durations)
        prog.AddBoundingBoxConstraint(tmin, np.full(K, o.max_piece_s), Tv)
        for pieces, seconds in problem.leg_min_durations:
            prog.AddLinearConstraint(np.ones((1, len(pieces))), [seconds], [np.inf], Tv[list(pieces)])
        speed_caps, acc_caps = problem.caps(self.limits.speed_max, self.limits.acc_max)
        for order, caps in ((1, speed_caps), (2, acc_caps)):
            kc = knot_caps(caps)
            for i in np.flatnonzero(kc > 0):
                bound = np.full(3, kc[i] / datum_scale[order])
                prog.AddBoundingBoxConstraint(-bound, bound, X[i, order])
        dyn = DynamicsEvaluator(self.model, self.limits, K, samples, problem.yaw, margin, problem.chart, flatness,
                                x_ref, problem.piece_speed_max, problem.piece_acc_max)
        if dyn.num_rows:
            b = prog.AddConstraint(_as_drake_function(dyn.evaluate, K, scale), dyn.lower, dyn.upper, x,
                                   description="flatness_limits")
            b.evaluator().SetGradientSparsityPattern(dyn.sparsity())
        regions = RegionEvaluator(problem.piece_regions)
        if regions.num_rows:
            b = prog.AddConstraint(_as_drake_function(regions.evaluate, K, scale), regions.lower,
                                   regions.upper, x, description="piece_in_region")
            b.evaluator().SetGradientSparsityPattern(regions.sparsity())
        prog.AddLinearCost(np.ones(K), 0.0, Tv)
        jerk = _jerk_cost_function(K, o.smoothness_weight, scale) if o.smoothness_weight > 0 else None
        if jerk is not None:
            prog.AddCost(jerk, x, description="jerk")
        n_knot = 12 * (K + 1)
        tracker = FeasibleIterateTracker(
            self, problem, dyn, regions, K, scale, tmin, o.max_piece_s, float(o.constraint_tolerance),
            objective=lambda z: float(np.sum(z[n_knot:])) + (jerk(z) if jerk is not None else 0.0))
        prog.AddVisualizationCallback(tracker, x)
        prog.SetInitialGuess(x, np.concatenate([start.knots.reshape(-1) / scale, start.durations]))
        opts = SolverOptions()
        if o.solver == "ipopt":
            solver = IpoptSolver()
            sid = solver.solver_id()
            opts.SetOption(sid, "max_iter", int(o.max_iterations))
            opts.SetOption(sid, "tol", float(o.tolerance))
            opts.SetOption(sid, "acceptable_tol", 1e-4)
            opts.SetOption(sid, "print_level", 0)
            opts.SetOption(sid, "mu_strategy", "adaptive")
            # Drake gives IPOPT no Hessian, so it runs quasi-Newton (L-BFGS);
            # a longer memory converges in far fewer iterations here.
            opts.SetOption(sid, "limited_memory_max_history", int(o.lbfgs_history))
            # Tighter than the default 1e-4: the set residual is checked at 1e-6.
            opts.SetOption(sid, "constr_viol_tol", float(o.constraint_tolerance))
            opts.SetOption(sid, "spral_scaling", str(o.linear_solver_scaling))
        else:
            solver = SnoptSolver()
            sid = solver.solver_id()
            opts.SetOption(sid, "Major iterations limit", int(o.max_iterations))
            opts.SetOption(sid, "Major optimality tolerance", float(o.tolerance))
        result = solver.Solve(prog, None, opts)
        sol = result.GetSolution(x)
        knots = (sol[: 12 * (K + 1)] * scale).reshape(K + 1, 4, 3)
        traj = PiecewiseHermite(knots, sol[12 * (K + 1):].copy())
        best_seen = tracker.best if not result.is_success() else None
        return traj, result.is_success(), str(result.get_solution_result()), best_seen

    def _flatness_usage(self, traj: PiecewiseHermite, problem: TraversalProblem) -> float:
        """Largest fraction of its limit any rotor thrust or body rate uses."""
        from acdc_drake.planning.checks import evaluate_limits

        if problem.chart == "transport":
            return np.inf
        s = evaluate_limits(traj, self.model, self.limits, 250.0, yaw=problem.yaw, chart=problem.chart)
        L = self.limits
        mid, half = 0.5 * (L.thrust_min_N + L.thrust_max_N), 0.5 * (L.thrust_max_N - L.thrust_min_N)
        w = s["body_rates"]
        return float(max(np.abs(s["rotor_thrusts"] - mid).max() / half,
                         np.abs(w[:, :2]).max() / L.body_rate_xy, np.abs(w[:, 2]).max() / L.body_rate_z))

    def _flatness_needed(self, traj, problem) -> bool:
        # Far from their limits at the warm start: leave them out of the
        # program (cheaper, better conditioned); re-checked after each round.
        return self._flatness_usage(traj, problem) > self.options.flatness_screen_fraction

    def _flatness_holds(self, traj, problem) -> bool:
        # A solution of the program without them that meets them anyway is
        # also optimal for the program with them: no second solve needed.
        return self._flatness_usage(traj, problem) <= 1.0

    def _set_residual(self, traj: PiecewiseHermite, problem: TraversalProblem) -> float:
        worst = 0.0
        for i, sets in enumerate(problem.knot_sets):
            p = traj.knots[i, 0]
            for s in sets:
                if isinstance(s, HPolytope):
                    worst = max(worst, np.max(s.A @ p - s.b, initial=0.0),
                                np.max(np.abs(s.A_eq @ p - s.b_eq), initial=0.0))
                else:
                    worst = max(worst, np.linalg.norm(p - s.center) - s.radius)
        rest = [i for i in problem.rest_knots if 0 < i < problem.num_pieces]
        if rest:
            worst = max(worst, float(np.abs(traj.knots[rest, 1:]).max()))
        cps = traj.control_points()
        for k, reg in enumerate(problem.piece_regions):
            if reg is not None:
                worst = max(worst, float(np.max(cps[k] @ reg.A.T - reg.b)))
        return worst

    def time_scale_to_limits(self, traj: PiecewiseHermite, problem: TraversalProblem,
                             max_scale: float = 3.0, precision: float = 1e-3):
        """Smallest uniform slow-down lambda >= 1 after which the trajectory meets
        every limit at the check rate.  Slowing down by lambda keeps the path
        (and so every set and region constraint) exactly and scales
        velocities by 1/lambda, accelerations by 1/lambda^2, ...; gravity
        makes it not exactly monotone, so the bracket is checked, not assumed."""

        if self._dense_check(traj, problem) == 0.0:
            return traj, 1.0
        coarse = min(250.0, self.options.check_rate_hz)
        lo, hi = 1.0, 1.0
        while True:
            hi *= 1.05
            if hi > max_scale:
                return None, np.inf
            if self._dense_check(_time_scaled(traj, hi), problem, rate_hz=coarse) == 0.0:
                break
            lo = hi
        lam = self._smallest_feasible_scale(traj, problem, lo, hi, precision)
        return _time_scaled(traj, lam), lam

    def solve(self, problem: TraversalProblem) -> TraversalResult:
        """Warm start, then rounds of the nonlinear solve.  After each round the
        1 kHz check decides; if it finds the limits broken between samples
        the iterate is slowed down uniformly until none is left, and the
        result seeds the next round (restarting the solver from a feasible
        point).  The best feasible trajectory wins.  On solver failure,
        retry from a slower start; if every try fails, return the feasible
        warm start and say so."""
        self._validate(problem)
        o = self.options
        t0, c0 = time.perf_counter(), time.process_time()
        start = self.feasible_warm_start(problem)
        attempts = []
        best = None  # (trajectory, converged, status, slow-down)
        seed = start
        failures = 0
        flatness = self._flatness_needed(start, problem)
        x_ref = None  # racing: heading history of the best solution so far
        for round_ in range(max(1, o.nlp_rounds) + o.retries):
            traj, ok, status, best_seen = self._solve_nlp(problem, seed, o.samples_per_piece, o.constraint_margin,
                                                          flatness, x_ref)
            finite = np.all(np.isfinite(traj.knots)) and np.all(traj.durations > 0)
            residual = self._set_residual(traj, problem) if finite else np.inf
            usable = finite and residual <= SET_RESIDUAL_M
            if not usable and best_seen is not None:
                # The last iterate breaks a constraint: the best feasible point
                # the solver passed stands in for it.
                traj, best_seen, usable = best_seen, None, True
                residual = self._set_residual(traj, problem)
                status += " (best feasible iterate)"
            entry = {"round": round_, "status": status, "success": ok, "nlp_duration": traj.duration,
                     "set_residual_m": float(residual),
                     "flatness_constraints": flatness, "heading_fixed": x_ref is not None}
            attempts.append(entry)
            if usable and not flatness and not self._flatness_holds(traj, problem):
                # Screened-out limits broken: solve again with them.
                flatness = True
                entry["rejected"] = "breaks a rotor/body-rate limit left out of the program; solving again with them"
                seed = _time_scaled(traj, 1.1) if self._dense_check(traj, problem) else traj
                continue
            fixed, lam = (self.time_scale_to_limits(traj, problem) if usable else (None, np.inf))
            if best_seen is not None:
                # Stopped at the cap: the best feasible point it passed may
                # beat its last iterate once both meet the limits at 1 kHz.
                seen_fixed, seen_lam = self.time_scale_to_limits(best_seen, problem)
                entry["best_feasible_iterate_s"] = best_seen.duration
                if seen_fixed is not None and (fixed is None or seen_fixed.duration < fixed.duration):
                    fixed, lam, traj = seen_fixed, seen_lam, best_seen
                    status += " (best feasible iterate)"
                    entry["status"] = status
            entry["time_scale"] = lam
            if fixed is None:
                entry["rejected"] = "breaks a set/region constraint, is not finite or is far too fast"
                failures += 1
                if failures > o.retries or best is not None:
                    break
                seed = _time_scaled(start, 1.5**failures)  # retry from a slower start
                continue
            improved = best is None or fixed.duration < best[0].duration * (1 - 1e-3)
            if improved and fixed.duration < start.duration:
                best = (fixed, ok and lam == 1.0, status, lam)
            if problem.chart == "transport" and x_ref is None and o.nlp_rounds > 1:
                # Next rounds: exact limits for the heading history found so far
                # instead of the worst case over all headings.
                x_ref = self.heading_history(best[0] if best else fixed, o.samples_per_piece)
                seed = best[0] if best else fixed
                continue
            if (ok and lam == 1.0) or not improved or len([a for a in attempts if "rejected" not in a]) >= o.nlp_rounds:
                break
            if x_ref is not None:
                x_ref = self.heading_history(best[0], o.samples_per_piece)
                seed = best[0]
                continue
            seed = fixed
        solve_s = time.perf_counter() - t0
        if best is None:
            msg = "; ".join(f"{a['status']}" + (f" ({a['rejected']})" if "rejected" in a else "") for a in attempts)
            log.warning("time-optimal solve failed (%s); returning the feasible warm start", msg)
            return TraversalResult(start, solve_s, False, "warm start only: " + msg,
                                   self._dense_check(start, problem, exact=True), start.duration, attempts,
                                   time.process_time() - c0)
        traj, converged, status, lam = best
        rounds = len(attempts)
        note = f"{status} ({rounds} round{'s' if rounds > 1 else ''})"
        if lam != 1.0:
            note += f"; slowed down x{lam:.4f} to meet the limits between samples"
        return TraversalResult(traj, solve_s, converged, note, self._dense_check(traj, problem, exact=True),
                               start.duration, attempts, time.process_time() - c0)
