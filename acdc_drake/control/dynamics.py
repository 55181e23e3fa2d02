"""Quadrotor rigid-body dynamics as plain, batched numpy.

State x (17): position p_W (3), unit quaternion q_WB = (w, x, y, z) (4),
velocity v_W (3), body rates w_B (3), rotor thrusts T (4).
Input u (4): commanded rotor thrusts, clamped to the rotor limits; each
rotor follows its command with a first-order lag.

Forces: rotor thrust along body +z, gravity, linear drag
-R diag(d) R^T (v - v_wind) and an optional extra world acceleration
(disturbance estimate).  Torques: rotor thrust moments, rotor drag (yaw)
torques, gyroscopic term, optional extra body angular acceleration.

Every function accepts a leading batch dimension so that the controller can
linearise all horizon nodes in one call.
"""

from __future__ import annotations

import numpy as np

from acdc_drake.core.vehicle import VehicleParams

NX = 17
NU = 4
P, Q, V, W, T = slice(0, 3), slice(3, 7), slice(7, 10), slice(10, 13), slice(13, 17)


def quat_to_rotation(q: np.ndarray) -> np.ndarray:
    """R_WB for quaternions q (..., 4) in (w, x, y, z) order (need not be unit)."""
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def quat_yaw(q: np.ndarray) -> np.ndarray:
    """Heading of the body x axis in the world x-y plane."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def quat_from_yaw(yaw: float) -> np.ndarray:
    return np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def hover_state(vehicle: VehicleParams, position=(0.0, 0.0, 1.0), yaw: float = 0.0) -> np.ndarray:
    x = np.zeros(NX)
    x[P] = position
    x[Q] = quat_from_yaw(yaw)
    x[T] = vehicle.hover_thrust_n()
    return x


class QuadrotorDynamics:
    """The continuous-time dynamics of one vehicle, vectorised over a batch."""

    def __init__(self, vehicle: VehicleParams):
        self.vehicle = vehicle
        self.mass = vehicle.mass_kg
        self.g = vehicle.gravity_m_s2
        self.J = np.asarray(vehicle.inertia_kgm2, dtype=float)  # principal axes
        self.mixer = vehicle.mixer()
        self.drag = np.asarray(vehicle.linear_drag_n_s_m, dtype=float)
        self.tau_motor = vehicle.motor_time_constant_s
        self.t_min = vehicle.rotor_thrust_min_n
        self.t_max = vehicle.rotor_thrust_max_n

    def derivatives(
        self,
        x: np.ndarray,
        u: np.ndarray,
        wind_W: np.ndarray | None = None,
        accel_W: np.ndarray | None = None,
        ang_accel_B: np.ndarray | None = None,
        quaternion_stabilisation: float = 0.0,
        clamp_command: bool = True,
    ) -> np.ndarray:
        """x_dot for states x (..., 17) and commands u (..., 4)."""
        q = x[..., Q]
        v = x[..., V]
        w = x[..., W]
        thrusts = x[..., T]
        R = quat_to_rotation(q)
        wrench = thrusts @ self.mixer.T  # (..., 4): F, tau_x, tau_y, tau_z
        v_rel = v if wind_W is None else v - wind_W
        v_rel_B = np.einsum("...ji,...j->...i", R, v_rel)
        drag_W = np.einsum("...ij,...j->...i", R, -self.drag * v_rel_B)
        accel = R[..., :, 2] * (wrench[..., :1] / self.mass) + drag_W / self.mass
        accel[..., 2] -= self.g
        if accel_W is not None:
            accel = accel + accel_W
        Jw = self.J * w
        ang_accel = (wrench[..., 1:] - np.cross(w, Jw)) / self.J
        if ang_accel_B is not None:
            ang_accel = ang_accel + ang_accel_B
        omega_quat = np.concatenate([np.zeros(w.shape[:-1] + (1,)), w], axis=-1)
        q_dot = 0.5 * quat_multiply(q, omega_quat)
        if quaternion_stabilisation:
            # Pull |q| back to 1 so integration error does not grow the norm.
            q_dot = q_dot - quaternion_stabilisation * (np.sum(q * q, axis=-1, keepdims=True) - 1.0) * q
        # The controller's prediction model does not clamp: its QP bounds the
        # commands, and a clamp would zero the linearisation at the limits.
        command = np.clip(u, self.t_min, self.t_max) if clamp_command else u
        t_dot = (command - thrusts) / self.tau_motor
        return np.concatenate([v, q_dot, accel, ang_accel, t_dot], axis=-1)

    def step(self, x, u, dt: float, substeps: int = 1, accel_W=None, ang_accel_B=None, clamp_command=True):
        """Advance by dt with RK4 (zero-order-hold command)."""
        h = dt / substeps

        def f(x_):
            return self.derivatives(x_, u, None, accel_W, ang_accel_B, clamp_command=clamp_command)

        for _ in range(substeps):
            k1 = f(x)
            k2 = f(x + 0.5 * h * k1)
            k3 = f(x + 0.5 * h * k2)
            k4 = f(x + h * k3)
            x = x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        return x

    def energy(self, x: np.ndarray) -> np.ndarray:
        """Kinetic plus potential energy (J)."""
        v = x[..., V]
        w = x[..., W]
        return 0.5 * self.mass * np.sum(v * v, axis=-1) + 0.5 * np.sum(self.J * w * w, axis=-1) + (
            self.mass * self.g * x[..., 2]
        )
