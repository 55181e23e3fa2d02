"""Model Predictive Contouring Control as a full nonlinear program (pure core).

The same problem as the real-time-iteration `mpcc.MpccSolver`, solved to
(bounded) convergence by IPOPT every control period instead of through one
QP about a linearisation:

  variables  X (N+1, 18) = quadrotor state (17) + progress theta,
             U (N, 5)    = rotor thrust commands (4) + progress speed
  min  sum_k  e_c' q_c e_c + q_l e_l^2 + q_v |v - v_ref(theta)|^2
            + q_yaw wrap(yaw(q) - yaw_ref(theta))^2 + q_n (|q|^2 - 1)^2
            + q_t (theta_k - t_k)^2                      (exact, not linearised)
            + the RTI's constant costs: hover, progress (q_s (v_theta - 1)^2
              - rho v_theta), body rates, thrust rates
  s.t. x_{k+1} = F(x_k, u_k)   the RK4 prediction model (integration_substeps
                               per horizon step), one multiple-shooting
                               constraint per node: the RTI's discretisation
       theta_{k+1} = theta_k + h v_theta,k,  x_0 = estimate,
       the RTI's limits: rotor thrusts, thrust slew, body rates, progress speed.

Solver speed (DESIGN.md section 5).  The program is built once; each step
only bounds, one cost coefficient vector and the parameters the Python
evaluators read (disturbance, clock) change.  Drake's IPOPT interface
evaluates every binding on its own and treats its Jacobian as dense over the
binding's variables, so the dynamics are one binding per node (a sparse
constraint Jacobian), preceded by one "batch" binding over all x_k, u_k
whose only job is to compute F and its Jacobians for all nodes in one
vectorised numpy call; the node bindings read that cache and compute for
themselves if it does not hold their inputs.  Every Python evaluator returns
numpy values and Jacobians (wrapped with `InitializeAutoDiff(value, J @
ExtractGradient(x))`) rather than running AutoDiff through numpy.  IPOPT
approximates the Hessian with L-BFGS (Drake passes it no Hessian).
"""

from __future__ import annotations

import logging
import time
from functools import partial

import numpy as np
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.solvers import IpoptSolver, MathematicalProgram, SolutionResult, SolverOptions

from acdc_drake.control.config import ControllerConfig, MpccWeights
from acdc_drake.control.dynamics import NX, QuadrotorDynamics, quat_yaw
from acdc_drake.control.mpcc import (
    NUA, NXA, THETA, MpccHorizon, MpccSolver, MpccStep, add_limits_and_regularisation,
    discrete_step_and_jacobians, first_input_bounds,
)
from acdc_drake.control.reference import ReferencePath
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.vehicle import VehicleParams

NY = 11  # tracking variables per node: p (3), q (4), v (3), theta

# IPOPT's SolverReturn codes (IpoptSolverDetails.status) after which the
# last iterate may still be used if it is feasible enough: a limit stopped a
# converging solve.
_IPOPT_LIMIT_CODES = {1: "iteration limit", 2: "cpu time limit", 3: "wall time limit", 4: "tiny step"}


class _DropIterationLimitWarning(logging.Filter):
    """Drake warns on every IPOPT iteration limit; here the limit is the
    per-period budget and its outcome is judged (and logged) by the caller."""

    def filter(self, record: logging.LogRecord) -> bool:
        return "IPOPT terminated after exceeding the maximum iteration limit" not in record.getMessage()


logging.getLogger("drake").addFilter(_DropIterationLimitWarning())


def tracking_cost(Y: np.ndarray, reference: ReferencePath, weights: MpccWeights, clock: np.ndarray | None = None):
    """The MPCC tracking cost of nodes 1..N and its gradient.

    Y (N, 11) holds per node p (3), q (4), v (3), theta.  Position error
    e = p - p_ref(theta) is weighted q_contour across the plan tangent and
    q_lag along it; the last node's position and yaw terms are scaled by
    `terminal_scale`.  `clock` (N,) are the plan times the nodes should be at
    (the schedule term), None for a pure contouring cost.  Returns
    (value, gradient (N, 11))."""
    w = weights
    n = len(Y)
    p, q, v, theta = Y[:, 0:3], Y[:, 3:7], Y[:, 7:10], Y[:, 10]
    p_r, v_r, yaw_r, yaw_rate_r = reference.evaluate(theta)
    a_r = reference.acceleration(theta)
    scale = np.ones(n)
    scale[-1] = w.terminal_scale
    grad = np.zeros_like(Y)

    # Contour and lag: e' (q_c (I - t t') + q_l t t') e, tangent t(theta).
    e = p - p_r
    speed = np.linalg.norm(v_r, axis=1)
    moving = speed > 1e-3  # as the RTI: no tangent where the plan stands still
    t = np.where(moving[:, None], v_r / np.maximum(speed, 1e-9)[:, None], 0.0)
    te = np.sum(t * e, axis=1)
    dq = w.lag - w.contour
    pos = w.contour * np.sum(e * e, axis=1) + dq * te**2
    g_p = 2 * w.contour * e + 2 * dq * te[:, None] * t
    dt_dtheta = np.where(moving[:, None], (a_r - np.sum(a_r * t, axis=1, keepdims=True) * t) / np.maximum(speed, 1e-9)[:, None], 0.0)
    g_theta = -np.sum(g_p * v_r, axis=1) + 2 * dq * te * np.sum(dt_dtheta * e, axis=1)
    value = np.sum(scale * pos)
    grad[:, 0:3] = scale[:, None] * g_p
    grad[:, 10] = scale * g_theta

    # Velocity against the plan velocity at the progress point.
    dv = v - v_r
    value += w.velocity * np.sum(dv * dv)
    grad[:, 7:10] = 2 * w.velocity * dv
    grad[:, 10] += -2 * w.velocity * np.sum(dv * a_r, axis=1)

    # Yaw (wrapped error) and the quaternion's unit norm.
    qw, qx, qy, qz = q.T
    a = 2 * (qw * qz + qx * qy)
    b = 1 - 2 * (qy * qy + qz * qz)
    da = 2 * np.stack([qz, qy, qx, qw], axis=1)
    db = np.stack([np.zeros(n), np.zeros(n), -4 * qy, -4 * qz], axis=1)
    dyaw_dq = (b[:, None] * da - a[:, None] * db) / (a * a + b * b)[:, None]
    e_yaw = np.angle(np.exp(1j * (quat_yaw(q) - yaw_r)))
    value += np.sum(w.yaw * scale * e_yaw**2)
    grad[:, 3:7] = (2 * w.yaw * scale * e_yaw)[:, None] * dyaw_dq
    grad[:, 10] += -2 * w.yaw * scale * e_yaw * yaw_rate_r
    norm_err = np.sum(q * q, axis=1) - 1.0
    value += w.quaternion_norm * np.sum(norm_err**2)
    grad[:, 3:7] += 4 * w.quaternion_norm * norm_err[:, None] * q

    # Schedule: progress near the clock (a cinematographic plan is timed).
    if clock is not None:
        lag_s = theta - clock
        value += w.schedule * np.sum(lag_s**2)
        grad[:, 10] += 2 * w.schedule * lag_s
    return float(value), grad


def _wrap_autodiff(value: np.ndarray, jacobian: np.ndarray, x: np.ndarray) -> np.ndarray:
    """AutoDiff outputs with value and d value / d x, chained to x's gradient."""
    return InitializeAutoDiff(value, jacobian @ ExtractGradient(x)).ravel()


class ShootingDynamics:
    """The multiple-shooting constraints x_{k+1} - F(x_k, u_k) = 0.

    `evaluate_batch` is bound to all (x_k, u_k) and runs first in each of
    IPOPT's constraint evaluations: it computes F (and, when called with
    AutoDiff, its Jacobians) for all nodes at once and caches them.
    `defect(k, .)` is node k's constraint over (x_k, u_k, x_{k+1}); it uses
    the cache when it holds exactly its inputs."""

    def __init__(self, model: QuadrotorDynamics, n_nodes: int, h: float, substeps: int):
        self.model, self.N, self.h, self.substeps = model, n_nodes, h, substeps
        self.accel_W = None
        self.ang_accel_B = None
        self.jacobian_evaluations = 0
        self._inputs = None  # (N, 21) the (x_k, u_k) the cache was computed at
        self._next = None  # (N, 17)
        self._jx = None  # (N, 17, 17) or None when only values were computed
        self._ju = None  # (N, 17, 4)

    def set_disturbance(self, accel_W, ang_accel_B) -> None:
        self.accel_W, self.ang_accel_B = accel_W, ang_accel_B
        self._inputs = None

    def step(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        return self.model.step(x, u, self.h, self.substeps, accel_W=self.accel_W, ang_accel_B=self.ang_accel_B,
                               clamp_command=False)

    def _with_jacobians(self, x, u):
        return discrete_step_and_jacobians(self.model, x, u, self.h, self.substeps, self.accel_W, self.ang_accel_B)

    def evaluate_batch(self, z: np.ndarray) -> np.ndarray:
        autodiff = z.dtype == object
        values = ExtractValue(z).ravel() if autodiff else np.asarray(z, float)
        N = self.N
        x = values[: N * NX].reshape(N, NX)
        u = values[N * NX:].reshape(N, 4)
        if autodiff:
            self._next, self._jx, self._ju = self._with_jacobians(x, u)
            self.jacobian_evaluations += 1
        else:
            self._next, self._jx, self._ju = self.step(x, u), None, None
        self._inputs = np.concatenate([x, u], axis=1)
        # A free row (bounds -inf..inf) that is always zero: it adds nothing
        # to the problem but gives this evaluator its place in the order.
        if autodiff:
            return InitializeAutoDiff(np.zeros(1), np.zeros((1, len(z)))).ravel()
        return np.zeros(1)

    def defect(self, k: int, z: np.ndarray) -> np.ndarray:
        autodiff = z.dtype == object
        values = ExtractValue(z).ravel() if autodiff else np.asarray(z, float)
        xu, x_next = values[: NX + 4], values[NX + 4:]
        cached = self._inputs is not None and np.array_equal(self._inputs[k], xu) and (not autodiff or self._jx is not None)
        if cached:
            f = self._next[k]
            jx, ju = (self._jx[k], self._ju[k]) if autodiff else (None, None)
        elif autodiff:
            f, jx, ju = (a[0] for a in self._with_jacobians(xu[None, :NX], xu[None, NX:]))
        else:
            f = self.step(xu[None, :NX], xu[None, NX:])[0]
        d = x_next - f
        if not autodiff:
            return d
        return _wrap_autodiff(d, np.hstack([-jx, -ju, np.eye(NX)]), z)


class MpccNlpSolver(MpccHorizon):
    """The MPCC as one nonlinear program, solved with IPOPT every period;
    same interface as `mpcc.MpccSolver`."""

    def __init__(self, vehicle: VehicleParams, config: ControllerConfig, reference: ReferencePath):
        self._init_horizon(vehicle, config, reference)
        if config.ipopt_max_iter < 1 or config.ipopt_tol <= 0 or config.ipopt_accept_defect <= 0 \
                or config.ipopt_max_wall_time_s < 0 or config.ipopt_lbfgs_history < 1:
            raise AcdcInputError(
                "controller: ipopt_max_iter and ipopt_lbfgs_history must be >= 1, ipopt_tol and ipopt_accept_defect "
                "> 0 and ipopt_max_wall_time_s >= 0 (0: no time limit)")
        self.solver = IpoptSolver()
        if not self.solver.available():
            raise AcdcInputError("controller.solver 'ipopt_nlp' needs IPOPT, which this pydrake build lacks; "
                                 "use solver 'rti_osqp'")
        self.options = SolverOptions()
        sid = self.solver.solver_id()
        for name, value in (
            ("print_level", 0), ("sb", "yes"),
            ("max_iter", int(config.ipopt_max_iter)), ("tol", float(config.ipopt_tol)),
            ("hessian_approximation", "limited-memory"),
            ("limited_memory_max_history", int(config.ipopt_lbfgs_history)),
            # A warm start sits close to the solution: start with a small
            # barrier parameter and do not push it far from active bounds.
            # (Monotone mu: one factorisation per iteration; the adaptive
            # rule spent most of the time in extra factorisations.)
            ("mu_strategy", "monotone"), ("mu_init", 1e-2), ("bound_push", 1e-6), ("bound_frac", 1e-6),
            # SPRAL (Drake's linear solver for IPOPT) on this small KKT
            # system: its default matching-based scaling and supernode size
            # made each factorisation ~4-6x slower (measured here).
            ("spral_scaling", "none"), ("spral_nemin", 4),
        ):
            self.options.SetOption(sid, name, value)
        if config.ipopt_max_wall_time_s > 0:
            self.options.SetOption(sid, "max_wall_time", float(config.ipopt_max_wall_time_s))
        self.shooting = ShootingDynamics(self.model, self.N, self.h, int(config.integration_substeps))
        self._clock = None
        self._build_program()

    # -- program structure (built once) -------------------------------------
    def _build_program(self):
        N, h = self.N, self.h
        prog = MathematicalProgram()
        self.X = prog.NewContinuousVariables(N + 1, NXA, "x")
        self.U = prog.NewContinuousVariables(N, NUA, "u")
        self.all_vars = np.concatenate([self.X.ravel(), self.U.ravel()])
        # Nonlinear dynamics: the batch evaluator first, then one binding per node.
        batch_vars = np.concatenate([self.X[:N, :NX].ravel(), self.U[:, :4].ravel()])
        prog.AddConstraint(self.shooting.evaluate_batch, [-np.inf], [np.inf], batch_vars, "shooting_batch")
        for k in range(N):
            prog.AddConstraint(partial(self.shooting.defect, k), np.zeros(NX), np.zeros(NX),
                               np.concatenate([self.X[k, :NX], self.U[k, :4], self.X[k + 1, :NX]]), f"shooting_{k}")
        # Progress integrates the progress speed.
        for k in range(N):
            prog.AddLinearEqualityConstraint(np.array([[1.0, -1.0, -h]]), np.zeros(1),
                                             [self.X[k + 1, THETA], self.X[k, THETA], self.U[k, 4]])
        self.initial = prog.AddBoundingBoxConstraint(np.zeros(NXA), np.zeros(NXA), self.X[0]).evaluator()
        self.first_input, self.first_rate_cost, self._u_lo, self._u_hi = add_limits_and_regularisation(
            prog, self.X, self.U, self.vehicle, self.config)
        self.tracking_vars = np.hstack([self.X[1:, 0:10], self.X[1:, THETA:THETA + 1]])  # (N, 11)
        prog.AddCost(self._tracking_cost, self.tracking_vars.ravel(), "mpcc_tracking")
        self.prog = prog
        self._guess_index = prog.FindDecisionVariableIndices(self.all_vars)

    def _tracking_cost(self, y: np.ndarray):
        autodiff = y.dtype == object
        Y = (ExtractValue(y) if autodiff else np.asarray(y, float)).reshape(self.N, NY)
        value, grad = tracking_cost(Y, self.reference, self.config.weights, self._clock)
        if not autodiff:
            return value
        return _wrap_autodiff(np.array([value]), grad.reshape(1, -1), y)[0]

    # -- per step ------------------------------------------------------------
    def reset(self, x0: np.ndarray, theta0: float | None = None):
        """The hover guess of the RTI, with the states rolled out through the
        model so that the first NLP starts dynamically consistent."""
        super().reset(x0, theta0)
        x = self.X_nom[0, :NX]
        for k in range(self.N):
            x = self.shooting.step(x[None], self.U_nom[k:k + 1, :4])[0]
            self.X_nom[k + 1, :NX] = x

    def _finite_at_guess(self) -> bool:
        X, U = self.X_nom, self.U_nom
        if not (np.all(np.isfinite(X)) and np.all(np.isfinite(U))):
            return False
        with np.errstate(all="ignore"):
            nxt = self.shooting.step(X[:self.N, :NX], U[:, :4])
            value, grad = tracking_cost(np.hstack([X[1:, 0:10], X[1:, THETA:THETA + 1]]), self.reference,
                                        self.config.weights, self._clock)
        return bool(np.all(np.isfinite(nxt)) and np.isfinite(value) and np.all(np.isfinite(grad)))

    def constraint_violation(self, X: np.ndarray, U: np.ndarray, x0: np.ndarray, first_lo, first_hi) -> float:
        """Largest violation of the program's constraints at (X, U), in their
        own units: shooting and progress defects, initial state, bounds,
        slew and body-rate limits."""
        N, h, veh = self.N, self.h, self.vehicle
        shoot = X[1:, :NX] - self.shooting.step(X[:N, :NX], U[:, :4])
        progress = X[1:, THETA] - X[:N, THETA] - h * U[:, 4]
        lo = np.tile(self._u_lo, (N, 1))
        hi = np.tile(self._u_hi, (N, 1))
        lo[0], hi[0] = first_lo, first_hi
        bounds = np.maximum(lo - U, U - hi)
        slew = np.abs(np.diff(U[:, :4], axis=0)) - self.config.thrust_slew_n_per_s * h
        w_max = np.asarray(veh.body_rate_max_rad_s, float)
        rates = np.abs(X[2:, 10:13]) - w_max
        return float(max(np.abs(shoot).max(), np.abs(progress).max(), np.abs(X[0] - x0).max(),
                         bounds.max(), slew.max(initial=0.0), rates.max(initial=0.0), 0.0))

    def solve(self, x: np.ndarray, u_prev: np.ndarray, accel_W=None, ang_accel_B=None, shift_s: float | None = None,
              plan_time: float | None = None) -> MpccStep:
        """One IPOPT solve from state estimate x (17) given the last command
        sent (4); arguments as `MpccSolver.solve`."""
        started = (time.perf_counter(), time.thread_time())
        self.shooting.set_disturbance(accel_W, ang_accel_B)
        theta0, x0 = self._start_step(x, shift_s)
        self.initial.set_bounds(x0, x0)
        first_lo, first_hi = first_input_bounds(self._u_lo, self._u_hi, u_prev, self._slew_first)
        self.first_input.set_bounds(first_lo, first_hi)
        w = self.config.weights
        self.first_rate_cost.UpdateCoefficients(2 * w.thrust_rate * np.eye(4), -2 * w.thrust_rate * u_prev)
        self._clock = None if plan_time is None else plan_time + self.h * np.arange(1, self.N + 1)
        guess = self.initial_guess()
        if not self._finite_at_guess():
            # IPOPT's linear solver (SPRAL) crashes the process on a
            # non-finite starting point instead of failing: refuse here.
            return self._finish_step(None, u_prev, theta0, started, (0.0, 0.0, 0.0, 0.0),
                                     "ipopt: not started, the state estimate or warm start gives non-finite values",
                                     solver_iterations=0)
        evaluations_before = self.shooting.jacobian_evaluations
        t1, c1 = time.perf_counter(), time.thread_time()
        result = self.solver.Solve(self.prog, guess, self.options)
        t2, c2 = time.perf_counter(), time.thread_time()
        code = int(result.get_solver_details().status)
        z = result.GetSolution(self.all_vars)
        X, U = self._split_solution(z)
        violation = self.constraint_violation(X, U, x0, first_lo, first_hi) if np.all(np.isfinite(z)) else np.inf
        converged = result.get_solution_result() == SolutionResult.kSolutionFound
        # A limit (iterations, time) may stop a solve that is still polishing
        # the cost: its iterate is usable if it satisfies the constraints.
        usable_at_limit = code in _IPOPT_LIMIT_CODES and violation <= self.config.ipopt_accept_defect
        ok = bool(np.isfinite(violation) and (converged or usable_at_limit))
        reason = "converged" if converged else _IPOPT_LIMIT_CODES.get(code, "failed")
        status = (f"ipopt: {result.get_solver_details().ConvertStatusToString()} ({reason}), "
                  f"max constraint violation {violation:.2e}")
        return self._finish_step((X.copy(), U.copy()) if ok else None, u_prev, theta0, started, (t1, t2, c1, c2),
                                 status, solver_iterations=self.shooting.jacobian_evaluations - evaluations_before)


def make_mpcc_solver(vehicle: VehicleParams, config: ControllerConfig, reference: ReferencePath):
    """The MPCC core that `config.solver` names."""
    solvers = {"rti_osqp": MpccSolver, "ipopt_nlp": MpccNlpSolver}
    if config.solver not in solvers:
        raise AcdcInputError(f"controller.solver {config.solver!r} is unknown; use one of {sorted(solvers)}")
    return solvers[config.solver](vehicle, config, reference)
