"""Safe fallback: a geometric (SE(3)) position controller that hovers where
the vehicle is and then lands, used when the MPCC cannot be trusted.  With
a map it first moves, level, to the nearest spot with a clear way down
(straight down from a path over a sofa lands on the sofa)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acdc_drake.control.dynamics import quat_to_rotation
from acdc_drake.core.vehicle import VehicleParams
from acdc_drake.planning.heading import smoothstep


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


def landing_spot(tmap, position, radius_m: float, floor_z: float = 0.0, search_m: float = 2.0,
                 ground_band_m: float = 0.1):
    """The nearest point at `position`'s height (xy within `search_m`) from
    which the way straight down is clear: no occupied voxel within
    `radius_m` (horizontally) of the vertical line between `floor_z +
    ground_band_m` (above the floor and what lies flat on it, a rug) and
    the height.  It must be reached along a level straight line whose
    map clearance is at least `radius_m`.  None when there is none."""
    p0 = np.asarray(position, float)
    res = tmap.resolution
    occ = tmap.occupied
    k_lo = int(np.floor((floor_z + ground_band_m - tmap.origin[2]) / res))
    k_hi = int(np.floor((p0[2] - tmap.origin[2]) / res))
    if k_hi < k_lo:
        return p0.copy()
    k_lo, k_hi = max(k_lo, 0), min(k_hi, occ.shape[2] - 1)
    # Columns with anything occupied in the band, then grown by the radius.
    blocked = occ[:, :, k_lo:k_hi + 1].any(axis=2)
    r = int(np.ceil(radius_m / res))
    disc = np.array([(i, j) for i in range(-r, r + 1) for j in range(-r, r + 1)
                     if (abs(i) - 0.5) ** 2 + (abs(j) - 0.5) ** 2 <= (radius_m / res) ** 2 or (i == 0 and j == 0)])
    n = int(np.ceil(search_m / res))
    offsets = np.array([(i, j) for i in range(-n, n + 1) for j in range(-n, n + 1)], float) * res
    offsets = offsets[np.linalg.norm(offsets, axis=1) <= search_m]
    offsets = offsets[np.argsort(np.linalg.norm(offsets, axis=1), kind="stable")]
    for off in offsets:
        spot = p0 + np.array([off[0], off[1], 0.0])
        c = tmap.index_of(spot)[0][:2]
        cells = c[None, :] + disc
        inside = np.all((cells >= 0) & (cells < np.array(occ.shape[:2])), axis=1)
        if not inside.all() or blocked[cells[:, 0], cells[:, 1]].any():
            continue
        d = float(np.linalg.norm(off))
        if d > 0:
            s = np.linspace(0.0, 1.0, max(2, int(np.ceil(d / (0.5 * res))) + 1))
            if np.min(tmap.clearance(p0[None, :] + s[:, None] * (spot - p0)[None, :])) < radius_m:
                continue
        return spot
    return None


class HoverAndLand:
    """Holds the position where it took over for `hover_s`, moves level to
    `landing_xy` if given (at `move_speed`, smoothly from rest to rest),
    then descends at `land_speed` to `floor_z` and stays there ("landed")."""

    def __init__(self, vehicle: VehicleParams, start_time: float, start_position, yaw: float,
                 hover_s: float = 1.0, land_speed: float = 0.3, floor_z: float = 0.0, landing_xy=None,
                 move_speed: float = 0.3):
        self.vehicle = vehicle
        self.t0 = start_time
        self.p0 = np.asarray(start_position, float).copy()
        self.yaw = yaw
        self.hover_s = hover_s
        self.land_speed = land_speed
        self.floor_z = floor_z
        self.p1 = self.p0.copy()
        if landing_xy is not None:
            self.p1[:2] = np.asarray(landing_xy, float)[:2]
        # A quintic smoothstep peaks at 1.875 x its mean speed.
        self.move_s = 1.875 * float(np.linalg.norm(self.p1 - self.p0)) / move_speed
        self.descent_s = max(self.p0[2] - floor_z, 0.0) / land_speed

    def phase(self, t: float) -> str:
        dt = t - self.t0
        if dt < self.hover_s + self.move_s:
            return "hover"
        if dt < self.hover_s + self.move_s + self.descent_s:
            return "landing"
        return "landed"

    def setpoint(self, t: float):
        dt = t - self.t0
        p = self.p0.copy()
        v = np.zeros(3)
        a = np.zeros(3)
        if dt >= self.hover_s and self.move_s > 0:
            h, dh, ddh = smoothstep((dt - self.hover_s) / self.move_s)
            step = self.p1 - self.p0
            p, v, a = self.p0 + h * step, dh / self.move_s * step, ddh / self.move_s**2 * step
        down = dt - self.hover_s - self.move_s
        if down >= 0:
            s = min(down, self.descent_s)
            p = self.p1.copy()
            p[2] = self.p0[2] - self.land_speed * s
            v, a = np.zeros(3), np.zeros(3)
            if s < self.descent_s:
                v[2] = -self.land_speed
        return p, v, a

    def thrusts(self, t: float, x: np.ndarray) -> np.ndarray:
        p, v, a = self.setpoint(t)
        return geometric_thrusts(self.vehicle, x, p, v, a, self.yaw)
