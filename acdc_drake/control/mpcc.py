"""Model Predictive Contouring Control, real-time-iteration form (pure core).

Decision variables over a horizon of N steps of length h:
  x_k (18) = quadrotor state (17, see `dynamics`) + progress theta (plan time)
  u_k (5)  = rotor thrust commands (4) + progress speed v_theta
Each step the model is linearised (batched finite differences of an RK4 step)
about the previous solution shifted by one control period, and one sparse QP
is solved with OSQP:

  min  sum_k  |e_contour|^2_qc + |e_lag|^2_ql + q_v |v - v_ref|^2 + q_yaw e_yaw^2
            + q_w |w|^2 + q_du |u_k - u_{k-1}|^2 + q_s (v_theta - 1)^2 - rho v_theta
  s.t. x_{k+1} = A_k x_k + B_k u_k + c_k,  x_0 = estimate,
       T_min <= T_cmd <= T_max, |T_cmd,k - T_cmd,k-1| <= slew * h,
       |w| <= w_max, 0 <= v_theta <= v_max.
A schedule term q_t (theta_k - t_k)^2 keeps progress near the clock, since a
cinematographic plan is timed.

Contour and lag errors are the components of p - p_ref(theta) across and
along the path tangent; the progress reward pushes theta forward, the lag
weight keeps theta at the projection of the vehicle onto the path.

The `MathematicalProgram` is built once; each step only coefficients and
bounds change (`UpdateCoefficients`, `set_bounds`) and `OsqpSolver.Solve` is
called directly with the shifted solution as the initial guess.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from pydrake.solvers import MathematicalProgram, OsqpSolver, SolverOptions

from acdc_drake.control.config import ControllerConfig
from acdc_drake.control.dynamics import NX, QuadrotorDynamics
from acdc_drake.control.reference import ReferencePath
from acdc_drake.core.vehicle import VehicleParams

NXA = NX + 1  # + progress
NUA = 5  # 4 thrusts + progress speed
THETA = NX
FD_EPS = 1e-6


@dataclass
class MpccStep:
    """What one controller step produced."""

    command: np.ndarray  # rotor thrust commands (4)
    success: bool
    solve_ms: float  # the OSQP call, wall clock
    step_ms: float  # linearisation + update + solve, wall clock
    solve_cpu_ms: float  # the same two in this thread's CPU time (robust to a
    step_cpu_ms: float  # machine shared with other processes)
    theta: float  # progress (plan time) at the current state
    predicted_states: np.ndarray  # (N+1, 18)
    status: str
    # IPOPT only: constraint-Jacobian evaluations in this solve (one per
    # iteration plus one at the start); None for the RTI's single QP.
    solver_iterations: int | None = None
    nominal_inputs: np.ndarray | None = None  # (N, 5) the next warm start's inputs


def discrete_step_and_jacobians(model: QuadrotorDynamics, x: np.ndarray, u: np.ndarray, h: float, substeps: int,
                                accel_W=None, ang_accel_B=None):
    """The prediction model's RK4 step x+ = F(x, u) for every node (rows of x
    (n, 17), u (n, 4)) and its Jacobians dF/dx (n, 17, 17), dF/du (n, 17, 4),
    by forward differences, all nodes and perturbations in one batched call.
    The RTI linearises with it; the NLP's shooting constraints use it too."""
    n = x.shape[0]
    n_pert = NX + 4
    xs = np.repeat(x[:, None, :], n_pert + 1, axis=1)
    us = np.repeat(u[:, None, :], n_pert + 1, axis=1)
    idx = np.arange(NX)
    xs[:, 1 + idx, idx] += FD_EPS
    uidx = np.arange(4)
    us[:, 1 + NX + uidx, uidx] += FD_EPS
    nxt = model.step(
        xs.reshape(-1, NX), us.reshape(-1, 4), h, substeps,
        accel_W=accel_W, ang_accel_B=ang_accel_B, clamp_command=False,
    ).reshape(n, n_pert + 1, NX)
    f0 = nxt[:, 0, :]
    J = (nxt[:, 1:, :] - f0[:, None, :]) / FD_EPS  # (n, 21, 17): d f_i / d z_j stored [j, i]
    return f0, np.transpose(J[:, :NX, :], (0, 2, 1)), np.transpose(J[:, NX:, :], (0, 2, 1))


def add_limits_and_regularisation(prog: MathematicalProgram, X, U, vehicle: VehicleParams, config: ControllerConfig):
    """The constraints and the constant costs that the RTI QP and the full
    NLP share: rotor-thrust and progress-speed bounds, thrust slew between
    horizon steps, body-rate limits, hover/progress/rate penalties.

    Returns (first_input_bounds, first_rate_cost, lo_u, hi_u): the first
    input's bounds and the cost against the last command sent change every
    step."""
    N = U.shape[0]
    h, w = config.horizon_step_s, config.weights
    t_lo, t_hi = vehicle.rotor_thrust_min_n, vehicle.rotor_thrust_max_n
    lo_u = np.array([t_lo] * 4 + [0.0])
    hi_u = np.array([t_hi] * 4 + [config.progress_speed_max])
    first_input = prog.AddBoundingBoxConstraint(lo_u, hi_u, U[0]).evaluator()
    for k in range(1, N):
        prog.AddBoundingBoxConstraint(lo_u, hi_u, U[k])
    # Thrust slew between consecutive commands.
    slew = config.thrust_slew_n_per_s * h
    D = np.hstack([-np.eye(4), np.eye(4)])
    for k in range(1, N):
        prog.AddLinearConstraint(D, -slew * np.ones(4), slew * np.ones(4), np.concatenate([U[k - 1, :4], U[k, :4]]))
    # Body-rate limits.  (Progress is not bounded by the plan's end: past
    # it the reference holds its last point, and a bound there makes the
    # QP degenerate and slow.)  Node 1 is left free so
    # that a disturbed initial rate cannot make the QP infeasible.
    w_max = np.asarray(vehicle.body_rate_max_rad_s, float)
    for k in range(2, N + 1):
        prog.AddBoundingBoxConstraint(-w_max, w_max, X[k, 10:13])

    # Constant costs.
    hover = vehicle.hover_thrust_n()
    for k in range(N):
        uk = U[k]
        prog.AddQuadraticCost(2 * w.thrust_hover * np.eye(4), -2 * w.thrust_hover * hover * np.ones(4), uk[:4])
        # progress: q_s (v - 1)^2 - rho v
        prog.AddQuadraticCost(np.array([[2 * w.progress_speed]]), np.array([-2 * w.progress_speed - w.progress_reward]), uk[4:5])
        if k >= 1:
            Qd = 2 * w.thrust_rate * np.block([[np.eye(4), -np.eye(4)], [-np.eye(4), np.eye(4)]])
            prog.AddQuadraticCost(Qd, np.zeros(8), np.concatenate([U[k - 1, :4], uk[:4]]))
    for k in range(1, N + 1):
        prog.AddQuadraticCost(2 * w.body_rate * np.eye(3), np.zeros(3), X[k, 10:13])
    # Smoothness against the command already sent (b changes each step).
    first_rate_cost = prog.AddQuadraticCost(2 * w.thrust_rate * np.eye(4), np.zeros(4), U[0, :4]).evaluator()
    return first_input, first_rate_cost, lo_u, hi_u


def first_input_bounds(lo_u, hi_u, u_prev, slew_first):
    """Bounds of the first command: rotor limits intersected with the slew
    window around the command already sent."""
    lo, hi = lo_u.copy(), hi_u.copy()
    lo[:4] = np.maximum(lo[:4], u_prev - slew_first)
    hi[:4] = np.minimum(hi[:4], u_prev + slew_first)
    lo[:4] = np.minimum(lo[:4], hi[:4])
    return lo, hi


class MpccHorizon:
    """What both MPCC solvers share: the horizon, the nominal (warm-start)
    trajectory X_nom (N+1, 18) / U_nom (N, 5) and how it is started and
    shifted between control periods."""

    def _init_horizon(self, vehicle: VehicleParams, config: ControllerConfig, reference: ReferencePath):
        self.vehicle = vehicle
        self.config = config
        self.reference = reference
        self.model = QuadrotorDynamics(vehicle)
        self.N = int(config.horizon_steps)
        self.h = float(config.horizon_step_s)
        if self.N < 2 or self.h <= 0:
            from acdc_drake.core.errors import AcdcInputError

            raise AcdcInputError("controller: horizon_steps must be >= 2 and horizon_step_s > 0")
        self._slew_first = config.thrust_slew_n_per_s * max(config.control_period_s, self.h)
        self.X_nom = None  # (N+1, 18)
        self.U_nom = None  # (N, 5)

    def warm_start(self) -> tuple[np.ndarray, np.ndarray] | None:
        """A copy of the nominal trajectory (X_nom, U_nom), None before the
        first step.  A controller keeps it in its Context between steps and
        hands it back with `set_warm_start`, so one solver serves any
        number of simulations."""
        return None if self.X_nom is None else (self.X_nom.copy(), self.U_nom.copy())

    def set_warm_start(self, warm: tuple[np.ndarray, np.ndarray] | None) -> None:
        """Continue from `warm` (as `warm_start` returned it); None starts afresh."""
        self.X_nom, self.U_nom = (None, None) if warm is None else (warm[0].copy(), warm[1].copy())

    def reset(self, x0: np.ndarray, theta0: float | None = None):
        """Start from state x0 (17) with a hover guess; theta0 defaults to the
        plan time whose position is nearest to x0 in the first seconds."""
        if theta0 is None:
            ref = self.reference
            window = ref.times[ref.times <= ref.t_start + 2.0]
            d = np.linalg.norm(ref.position(window) - x0[:3], axis=1)
            theta0 = float(window[int(np.argmin(d))])
        X = np.tile(np.concatenate([x0, [theta0]]), (self.N + 1, 1))
        X[:, THETA] = theta0 + self.h * np.arange(self.N + 1)
        U = np.tile(np.concatenate([np.full(4, self.vehicle.hover_thrust_n()), [1.0]]), (self.N, 1))
        self.X_nom, self.U_nom = X, U

    def initial_guess(self) -> np.ndarray:
        """The nominal trajectory as a vector in the program's variable order
        (Drake stores a matrix of variables column by column)."""
        guess = np.empty(len(self._guess_index))
        guess[self._guess_index] = np.concatenate([self.X_nom.ravel(), self.U_nom.ravel()])
        return guess

    def shift(self, dt: float):
        """Move the nominal trajectory dt forward in time (interpolating)."""
        N, h = self.N, self.h
        t_nodes = np.arange(N + 1) * h
        t_new = t_nodes + dt
        X = np.empty_like(self.X_nom)
        for j in range(NXA):
            X[:, j] = np.interp(t_new, t_nodes, self.X_nom[:, j])
        U = np.empty_like(self.U_nom)
        for j in range(NUA):
            U[:, j] = np.interp(t_new[:-1], t_nodes[:-1], self.U_nom[:, j])
        X[:, 3:7] /= np.linalg.norm(X[:, 3:7], axis=1, keepdims=True)
        self.X_nom, self.U_nom = X, U


    def _start_step(self, x: np.ndarray, shift_s: float | None) -> tuple[float, np.ndarray]:
        """Shift (or start) the nominal trajectory and pin its first node to
        the estimate x (17); returns (theta0, x0 (18))."""
        if self.X_nom is None:
            self.reset(x)
        else:
            self.shift(self.config.control_period_s if shift_s is None else shift_s)
        theta0 = float(self.X_nom[0, THETA])
        x0 = np.concatenate([x, [theta0]])
        self.X_nom[0] = x0
        return theta0, x0

    def _split_solution(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        X = z[: (self.N + 1) * NXA].reshape(self.N + 1, NXA)
        U = z[(self.N + 1) * NXA:].reshape(self.N, NUA)
        return X, U

    def _finish_step(self, accepted: tuple[np.ndarray, np.ndarray] | None, u_prev: np.ndarray, theta0: float,
                     started: tuple[float, float], solve_window: tuple[float, float, float, float], status: str,
                     solver_iterations: int | None = None) -> MpccStep:
        """Adopt an accepted solution (X, U) as the next warm start and send
        its first rotor command, or keep the last command; `started` is
        (perf_counter, thread_time) at the step's start, `solve_window`
        (t1, t2, c1, c2) around the solver call."""
        if accepted is not None:
            self.X_nom, self.U_nom = accepted
            command = np.clip(self.U_nom[0, :4], self.vehicle.rotor_thrust_min_n, self.vehicle.rotor_thrust_max_n)
        else:
            command = np.asarray(u_prev, float).copy()
        t0, c0 = started
        t1, t2, c1, c2 = solve_window
        return MpccStep(
            command=command,
            success=accepted is not None,
            solve_ms=1e3 * (t2 - t1),
            step_ms=1e3 * (time.perf_counter() - t0),
            solve_cpu_ms=1e3 * (c2 - c1),
            step_cpu_ms=1e3 * (time.thread_time() - c0),
            theta=theta0,
            predicted_states=self.X_nom.copy(),
            status=status,
            solver_iterations=solver_iterations,
            nominal_inputs=self.U_nom.copy(),
        )


class MpccSolver(MpccHorizon):
    """The real-time-iteration MPCC: one OSQP QP per control period."""

    def __init__(self, vehicle: VehicleParams, config: ControllerConfig, reference: ReferencePath):
        self._init_horizon(vehicle, config, reference)
        self.solver = OsqpSolver()
        self.options = SolverOptions()
        sid = self.solver.solver_id()
        self.options.SetOption(sid, "eps_abs", config.osqp_eps)
        self.options.SetOption(sid, "eps_rel", config.osqp_eps)
        self.options.SetOption(sid, "max_iter", config.osqp_max_iter)
        self.options.SetOption(sid, "polishing", int(config.osqp_polish))
        self.options.SetOption(sid, "verbose", 0)
        self._build_program()

    # -- program structure (built once) -------------------------------------
    def _build_program(self):
        N, cfg, veh = self.N, self.config, self.vehicle
        w = cfg.weights
        prog = MathematicalProgram()
        self.X = prog.NewContinuousVariables(N + 1, NXA, "x")
        self.U = prog.NewContinuousVariables(N, NUA, "u")
        self.all_vars = np.concatenate([self.X.ravel(), self.U.ravel()])
        nxv = (N + 1) * NXA

        def xi(k, j):  # index of x_k[j] in all_vars
            return k * NXA + j

        def ui(k, j):
            return nxv + k * NUA + j

        # Dynamics: rows k*NXA..: x_{k+1} - A_k x_k - B_k u_k = c_k.  The
        # sparsity pattern is fixed; only values change.
        rows, cols = [], []
        for k in range(N):
            for i in range(NXA):
                rows.append(k * NXA + i)
                cols.append(xi(k + 1, i))
                for j in range(NXA):
                    rows.append(k * NXA + i)
                    cols.append(xi(k, j))
                for j in range(NUA):
                    rows.append(k * NXA + i)
                    cols.append(ui(k, j))
        self._dyn_rows = np.array(rows)
        self._dyn_cols = np.array(cols)
        n_rows = N * NXA
        self._dyn_shape = (n_rows, len(self.all_vars))
        A0 = sp.csc_matrix((np.ones(len(rows)), (self._dyn_rows, self._dyn_cols)), shape=self._dyn_shape)
        self.dynamics = prog.AddLinearEqualityConstraint(A0, np.zeros(n_rows), self.all_vars).evaluator()
        A0.sort_indices()
        self._dyn_template = A0
        # Order in which csc stores the (row, col) pairs, to refill values fast.
        key = self._dyn_cols * n_rows + self._dyn_rows
        self._dyn_order = np.argsort(key, kind="stable")

        # Initial state (bounds set each step).
        self.initial = prog.AddBoundingBoxConstraint(np.zeros(NXA), np.zeros(NXA), self.X[0]).evaluator()
        self.first_input, self.first_rate_cost, self._u_lo, self._u_hi = add_limits_and_regularisation(
            prog, self.X, self.U, veh, cfg)
        # Tracking costs per node over (p, q, v, theta), refilled each step.
        self.track_costs = []
        for k in range(1, N + 1):
            vars_k = np.concatenate([self.X[k, 0:3], self.X[k, 3:7], self.X[k, 7:10], self.X[k, THETA:THETA + 1]])
            self.track_costs.append(prog.AddQuadraticCost(np.eye(11), np.zeros(11), vars_k).evaluator())
        self.prog = prog
        self._guess_index = prog.FindDecisionVariableIndices(self.all_vars)
        self._w_pos = (w.contour, w.lag)

    def _linearise(self, accel_W, ang_accel_B):
        """A_k, B_k, c_k of the discrete model about the nominal, all nodes at once."""
        N, h = self.N, self.h
        f0, Jx, Ju = discrete_step_and_jacobians(self.model, self.X_nom[:N, :NX], self.U_nom[:, :4], h,
                                                 self.config.integration_substeps, accel_W, ang_accel_B)
        A = np.zeros((N, NXA, NXA))
        B = np.zeros((N, NXA, NUA))
        A[:, :NX, :NX] = Jx
        B[:, :NX, :4] = Ju
        A[:, THETA, THETA] = 1.0
        B[:, THETA, 4] = h
        fa = np.concatenate([f0, (self.X_nom[:N, THETA] + h * self.U_nom[:, 4])[:, None]], axis=1)
        c = fa - np.einsum("kij,kj->ki", A, self.X_nom[:N]) - np.einsum("kij,kj->ki", B, self.U_nom)
        return A, B, c

    def _update_dynamics(self, A, B, c):
        N = self.N
        blocks = np.concatenate([np.ones((N, NXA, 1)), -A, -B], axis=2)  # per row: x_{k+1}, x_k (18), u_k (5)
        vals = blocks.reshape(-1)[self._dyn_order]
        M = self._dyn_template
        M.data[:] = vals
        self.dynamics.UpdateCoefficients(M, c.ravel())

    def _update_tracking(self, plan_time):
        N, w = self.N, self.config.weights
        X = self.X_nom[1:]
        theta = X[:, THETA]
        p_r, v_r, yaw_r, yaw_rate_r = self.reference.evaluate(theta)
        speed = np.linalg.norm(v_r, axis=1)
        tangent = np.where(speed[:, None] > 1e-3, v_r / np.maximum(speed, 1e-9)[:, None], 0.0)
        moving = speed > 1e-3
        q_c, q_l = w.contour, w.lag
        scale = np.ones(N)
        scale[-1] = w.terminal_scale
        # Residual r = M y + m, y = (p, q, v, theta); weights per row.
        M = np.zeros((N, 9, 11))
        m = np.zeros((N, 9))
        M[:, 0:3, 0:3] = np.eye(3)
        M[:, 0:3, 10] = -v_r  # d p_ref / d theta
        m[:, 0:3] = -(p_r - v_r * theta[:, None])
        M[:, 3:6, 7:10] = np.eye(3)
        m[:, 3:6] = -v_r
        q = X[:, 3:7]
        qw, qx, qy, qz = q.T
        a = 2 * (qw * qz + qx * qy)
        b = 1 - 2 * (qy * qy + qz * qz)
        yaw = np.arctan2(a, b)
        da = 2 * np.stack([qz, qy, qx, qw], axis=1)
        db = np.stack([np.zeros(N), np.zeros(N), -4 * qy, -4 * qz], axis=1)
        grad = (b[:, None] * da - a[:, None] * db) / (a * a + b * b)[:, None]
        yaw_err0 = np.angle(np.exp(1j * (yaw - yaw_r)))  # wrapped
        M[:, 6, 3:7] = grad
        M[:, 6, 10] = -yaw_rate_r
        m[:, 6] = yaw_err0 - np.einsum("ki,ki->k", grad, q) + yaw_rate_r * theta
        M[:, 7, 3:7] = 2 * q
        m[:, 7] = -1 - np.sum(q * q, axis=1)  # |q|^2 - 1 ~ 2 q0.q - |q0|^2 - 1
        # Schedule: progress should stay near the clock (the plan is timed).
        M[:, 8, 10] = 1.0
        if plan_time is not None:
            m[:, 8] = -(plan_time + self.h * np.arange(1, N + 1))
        # Row weights: position rows use the contour/lag matrix.
        Wp = q_c * (np.eye(3)[None] - np.einsum("ki,kj->kij", tangent, tangent)) + q_l * np.einsum("ki,kj->kij", tangent, tangent)
        Wp[~moving] = q_c * np.eye(3)
        Wr = np.zeros((N, 9, 9))
        Wr[:, 0:3, 0:3] = Wp * scale[:, None, None]
        Wr[:, 3:6, 3:6] = w.velocity * np.eye(3)
        Wr[:, 6, 6] = w.yaw * scale
        Wr[:, 7, 7] = w.quaternion_norm
        Wr[:, 8, 8] = 0.0 if plan_time is None else w.schedule
        MtW = np.einsum("kri,krs->kis", M, Wr)
        Qk = 2 * np.einsum("kis,ksj->kij", MtW, M)
        bk = 2 * np.einsum("kis,ks->ki", MtW, m)
        Qk += 1e-9 * np.eye(11)
        for k, cost in enumerate(self.track_costs):
            cost.UpdateCoefficients(Qk[k], bk[k])

    def solve(self, x: np.ndarray, u_prev: np.ndarray, accel_W=None, ang_accel_B=None, shift_s: float | None = None,
              plan_time: float | None = None) -> MpccStep:
        """One real-time iteration from state estimate x (17) given the last
        command sent (4).  `plan_time` (the clock on the plan's time axis)
        enables the schedule term; without it the controller is a pure
        contouring controller that may fall behind or run ahead in time."""
        started = (time.perf_counter(), time.thread_time())
        theta0, x0 = self._start_step(x, shift_s)
        A, B, c = self._linearise(accel_W, ang_accel_B)
        self._update_dynamics(A, B, c)
        self._update_tracking(plan_time)
        self.initial.set_bounds(x0, x0)
        self.first_input.set_bounds(*first_input_bounds(self._u_lo, self._u_hi, u_prev, self._slew_first))
        self.first_rate_cost.UpdateCoefficients(2 * self.config.weights.thrust_rate * np.eye(4), -2 * self.config.weights.thrust_rate * u_prev)
        guess = self.initial_guess()
        t1, c1 = time.perf_counter(), time.thread_time()
        result = self.solver.Solve(self.prog, guess, self.options)
        t2, c2 = time.perf_counter(), time.thread_time()
        accepted = None
        if result.is_success():
            z = result.GetSolution(self.all_vars)
            if np.all(np.isfinite(z)):
                X, U = self._split_solution(z)
                X[:, 3:7] /= np.linalg.norm(X[:, 3:7], axis=1, keepdims=True)
                accepted = (X, U)
        return self._finish_step(accepted, u_prev, theta0, started, (t1, t2, c1, c2), str(result.get_solution_result()))
