"""Safe fallback: a geometric (SE(3)) position controller that hovers where
the vehicle is and then lands, used when the MPCC cannot be trusted."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acdc_drake.control.dynamics import quat_to_rotation
from acdc_drake.core.vehicle import VehicleParams


@dataclass
class GeometricGains:
    position: float = 6.0
    velocity: float = 4.0
    attitude: float = 0.9  # N m / rad, scaled by inertia below
    rate: float = 0.12


def _vee(S):
    return np.array([S[2, 1], S[0, 2], S[1, 0]])


def geometric_thrusts(vehicle: VehicleParams, x: np.ndarray, p_des, v_des, a_des, yaw_des: float,
                      gains: GeometricGains = GeometricGains(), accel_disturbance=None) -> np.ndarray:
    """Rotor thrusts of a Lee-style geometric controller for state x (>= 13)."""
    m, g = vehicle.mass_kg, vehicle.gravity_m_s2
    J = np.asarray(vehicle.inertia_kgm2, float)
    R = quat_to_rotation(np.asarray(x[3:7], float))
    e_p = np.asarray(x[0:3]) - p_des
    e_v = np.asarray(x[7:10]) - v_des
    acc = -gains.position * e_p - gains.velocity * e_v + np.asarray(a_des) + np.array([0, 0, g])
    if accel_disturbance is not None:
        acc = acc - accel_disturbance
    # Never ask for more tilt than 35 degrees.
    acc[2] = max(acc[2], 0.3 * g)
    horiz = np.linalg.norm(acc[:2])
    max_h = acc[2] * np.tan(np.radians(35))
    if horiz > max_h:
        acc[:2] *= max_h / horiz
    F = m * acc
    b3 = F / np.linalg.norm(F)
    c1 = np.array([np.cos(yaw_des), np.sin(yaw_des), 0.0])
    b2 = np.cross(b3, c1)
    b2 /= np.linalg.norm(b2)
    R_des = np.column_stack([np.cross(b2, b3), b2, b3])
    e_R = 0.5 * _vee(R_des.T @ R - R.T @ R_des)
    w = np.asarray(x[10:13], float)
    scale = J / J[0]
    torque = -gains.attitude * scale * e_R - gains.rate * scale * w + np.cross(w, J * w)
    wrench = np.concatenate([[F @ R[:, 2]], torque])
    thrusts = np.linalg.solve(vehicle.mixer(), wrench)
    return np.clip(thrusts, vehicle.rotor_thrust_min_n, vehicle.rotor_thrust_max_n)


class HoverAndLand:
    """Holds the position where it took over for `hover_s`, then descends at
    `land_speed` to `floor_z` and stays there ("landed")."""

    def __init__(self, vehicle: VehicleParams, start_time: float, start_position, yaw: float,
                 hover_s: float = 1.0, land_speed: float = 0.3, floor_z: float = 0.0):
        self.vehicle = vehicle
        self.t0 = start_time
        self.p0 = np.asarray(start_position, float).copy()
        self.yaw = yaw
        self.hover_s = hover_s
        self.land_speed = land_speed
        self.floor_z = floor_z
        self.descent_s = max(self.p0[2] - floor_z, 0.0) / land_speed

    def phase(self, t: float) -> str:
        dt = t - self.t0
        if dt < self.hover_s:
            return "hover"
        if dt < self.hover_s + self.descent_s:
            return "landing"
        return "landed"

    def setpoint(self, t: float):
        dt = t - self.t0
        p = self.p0.copy()
        v = np.zeros(3)
        if dt >= self.hover_s:
            s = min(dt - self.hover_s, self.descent_s)
            p[2] = self.p0[2] - self.land_speed * s
            if s < self.descent_s:
                v[2] = -self.land_speed
        return p, v, np.zeros(3)

    def thrusts(self, t: float, x: np.ndarray) -> np.ndarray:
        p, v, a = self.setpoint(t)
        return geometric_thrusts(self.vehicle, x, p, v, a, self.yaw)
