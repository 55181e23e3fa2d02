"""The differential-flatness map of a quadrotor (`core.vehicle.QuadrotorModel`).

A quadrotor's position and yaw are flat outputs: from the acceleration a,
jerk j and snap s of the position and from yaw and its first two
derivatives one recovers, in closed form, the attitude, the collective
thrust, the body rates, the angular acceleration and, through the rotor
allocation matrix, the four rotor thrusts.  The planner constrains these at
dense samples; the checks recompute them at 1 kHz.

`flat_to_inputs` is written with sums of products and square roots only
(no abs, no max) so that it also runs on complex arrays: the planner takes
exact derivatives of it by the complex-step method.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.vehicle import QuadrotorModel


def load_cpc_quadrotor(path) -> tuple[QuadrotorModel, dict]:
    """Read a TOGT/CPC quadrotor file (`cpc_quad.yaml`).  Returns the model
    and its limits: rotor thrust [thrust_min, thrust_max] (N) and the body
    rate limits omega_max (rad/s, per body axis).

    As TOGT's own loader does, the rotor lever arms come from armLength and
    beta (l sin(beta), l cos(beta) = 0.106 m), not from the T_bm matrix in
    the file's comment (0.15 m)."""
    import yaml

    path = Path(path)
    if not path.exists():
        raise AcdcInputError(f"quadrotor file {path} does not exist: pass the path of cpc_quad.yaml")
    try:
        data = yaml.safe_load(path.read_text())
        model = QuadrotorModel(
            mass_kg=float(data["mass"]),
            gravity=float(data.get("gravity", 9.8066)),
            inertia=tuple(float(v) for v in data["inertia"]),
            arm_length_m=float(data["armLength"]),
            arm_angle_deg=float(data.get("beta", 45.0)),
            torque_coefficient=float(data["torCoeff"]),
        )
        limits = {
            "thrust_min_N": float(data.get("thrust_min", 0.0)),
            "thrust_max_N": float(data["thrust_max"]),
            "omega_max": [float(v) for v in data["omega_max"]],
        }
    except (KeyError, TypeError, ValueError) as exc:
        raise AcdcInputError(f"quadrotor file {path} lacks or mangles a field ({exc}); it needs "
                             "mass, inertia, armLength, beta, torCoeff, thrust_max, omega_max") from exc
    return model, limits


def _dot(u, v):
    return np.sum(u * v, axis=-1)


def _thrust_axis(model: QuadrotorModel, acc, jerk, snap):
    """Collective acceleration c (thrust / mass) and the thrust axis z with
    its first two time derivatives, from the position's acceleration, jerk
    and snap.  Complex-step safe."""
    f = acc + np.array([0.0, 0.0, model.gravity])
    c = np.sqrt(_dot(f, f))
    z = f / c[..., None]
    c_d = _dot(z, jerk)
    z_d = (jerk - c_d[..., None] * z) / c[..., None]
    c_dd = _dot(z_d, jerk) + _dot(z, snap)
    z_dd = (snap - c_dd[..., None] * z - 2.0 * c_d[..., None] * z_d) / c[..., None]
    return c, z, z_d, z_dd


def _cross(u, v):
    return np.stack(
        [
            u[..., 1] * v[..., 2] - u[..., 2] * v[..., 1],
            u[..., 2] * v[..., 0] - u[..., 0] * v[..., 2],
            u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0],
        ],
        axis=-1,
    )


def _jet_cross(a, b):
    """Second-order jets (value, d/dt, d2/dt2) of a cross product."""
    return (
        _cross(a[0], b[0]),
        _cross(a[1], b[0]) + _cross(a[0], b[1]),
        _cross(a[2], b[0]) + 2.0 * _cross(a[1], b[1]) + _cross(a[0], b[2]),
    )


def _tilt_rotate(z, s, v):
    """Jets of R_tilt(z) v, R_tilt the rotation about e3 x z taking e3 to z:
    R v = v + k x v + k x (k x v) / (1 + z_3), k = e3 x z."""
    k = tuple(np.stack([-zi[..., 1], zi[..., 0], np.zeros_like(zi[..., 0])], axis=-1) for zi in z)
    kv = _jet_cross(k, v)
    kkv = _jet_cross(k, kv)
    # product of the scalar jet s = 1 / (1 + z_3) with the vector jet kkv
    skkv = (
        s[0][..., None] * kkv[0],
        s[1][..., None] * kkv[0] + s[0][..., None] * kkv[1],
        s[2][..., None] * kkv[0] + 2.0 * s[1][..., None] * kkv[1] + s[0][..., None] * kkv[2],
    )
    return tuple(v[i] + kv[i] + skkv[i] for i in range(3))


def flat_to_inputs(model: QuadrotorModel, acc, jerk, snap, yaw, yaw_rate, yaw_acc, chart: str = "zxy") -> dict:
    """Attitude, thrust, body rates and rotor thrusts from flat outputs.

    acc, jerk, snap: (..., 3) world-frame derivatives of the position;
    yaw, yaw_rate, yaw_acc: (...) arrays.  `chart` says what yaw means:
    "zxy": the Z-X-Y construction of Mellinger & Kumar, y_body perpendicular
    to the heading (cos yaw, sin yaw, 0) (singular when the thrust is
    horizontal along the heading; fine for filming), "hopf": the rotation
    about the thrust axis after the minimal tilt from world z (Hopf
    fibration; singular only upside down; used for racing).  Returns a
    dict of arrays:
    "collective_acc" (thrust / mass, m/s^2), "z_body" (..., 3),
    "body_rates" (..., 3), "angular_acc" (..., 3), "rotor_thrusts" (..., 4).
    Body rates follow the Drake/ROS body frame (x forward, z up).
    """
    c, z, z_d, z_dd = _thrust_axis(model, acc, jerk, snap)

    zero = np.zeros_like(yaw)
    cy, sy = np.cos(yaw), np.sin(yaw)
    x_c = np.stack([cy, sy, zero], axis=-1)
    y_c = np.stack([-sy, cy, zero], axis=-1)
    x_c_d = yaw_rate[..., None] * y_c
    x_c_dd = yaw_acc[..., None] * y_c - (yaw_rate**2)[..., None] * x_c

    if chart == "hopf":
        zj = (z, z_d, z_dd)
        s0 = 1.0 / (1.0 + z[..., 2])
        s1 = -z_d[..., 2] * s0**2
        s2 = -z_dd[..., 2] * s0**2 + 2.0 * z_d[..., 2] ** 2 * s0**3
        sj = (s0, s1, s2)
        y_c_d = -yaw_rate[..., None] * x_c
        y_c_dd = -yaw_acc[..., None] * x_c - (yaw_rate**2)[..., None] * y_c
        x, x_d, _ = _tilt_rotate(zj, sj, (x_c, x_c_d, x_c_dd))
        y, y_d, y_dd = _tilt_rotate(zj, sj, (y_c, y_c_d, y_c_dd))
        return _finish(model, c, z, z_d, z_dd, x, x_d, y, y_d, y_dd)
    if chart != "zxy":
        raise ValueError(f"unknown attitude chart {chart!r}")

    u = _cross(z, x_c)
    un = np.sqrt(_dot(u, u))
    y = u / un[..., None]
    u_d = _cross(z_d, x_c) + _cross(z, x_c_d)
    u_dd = _cross(z_dd, x_c) + 2.0 * _cross(z_d, x_c_d) + _cross(z, x_c_dd)
    un_d = _dot(y, u_d)
    y_d = (u_d - un_d[..., None] * y) / un[..., None]
    un_dd = _dot(y_d, u_d) + _dot(y, u_dd)
    y_dd = (u_dd - un_dd[..., None] * y - 2.0 * un_d[..., None] * y_d) / un[..., None]
    x = _cross(y, z)
    x_d = _cross(y_d, z) + _cross(y, z_d)
    return _finish(model, c, z, z_d, z_dd, x, x_d, y, y_d, y_dd)


def _finish(model, c, z, z_d, z_dd, x, x_d, y, y_d, y_dd) -> dict:
    # R = [x y z]; z' = w2 x - w1 y and x' = w3 y - w2 z.
    omega = np.stack([-_dot(y, z_d), _dot(x, z_d), -_dot(y_d, x)], axis=-1)
    alpha = np.stack(
        [
            -(_dot(y_d, z_d) + _dot(y, z_dd)),
            _dot(x_d, z_d) + _dot(x, z_dd),
            -(_dot(y_dd, x) + _dot(y_d, x_d)),
        ],
        axis=-1,
    )
    inertia = np.asarray(model.inertia, dtype=float)
    torque = inertia * alpha + _cross(omega, inertia * omega)
    wrench = np.concatenate([(model.mass_kg * c)[..., None], torque], axis=-1)
    rotor = wrench @ np.linalg.inv(model.allocation()).T
    return {
        "collective_acc": c,
        "z_body": z,
        "x_body": x,
        "body_rates": omega,
        "angular_acc": alpha,
        "rotor_thrusts": rotor,
    }


def transport_bounds(model: QuadrotorModel, acc, jerk, snap) -> dict:
    """Chart-free bounds for a vehicle that never spins about its thrust axis.

    If the body frame is carried along the thrust direction z without
    rotation about it (w_z = 0, "parallel transport"), then |(w_x, w_y)| =
    |dz/dt| and |(alpha_x, alpha_y)| = |component of d2z/dt2 normal to z|
    exactly, whatever the heading; how they split between the body axes
    depends on the heading, so the rotor thrusts are bounded by their worst
    split.  These are sufficient conditions, singular only in free fall
    (zero thrust).  Complex-step safe.
    """
    c, z, z_d, z_dd = _thrust_axis(model, acc, jerk, snap)
    rate2 = _dot(z_d, z_d)
    z_dd_n = z_dd - _dot(z, z_dd)[..., None] * z
    ang2 = _dot(z_dd_n, z_dd_n)
    B = np.linalg.inv(model.allocation())  # rotor = B @ [m c, tau_x, tau_y, tau_z]
    inertia = np.asarray(model.inertia, dtype=float)
    j_xy = max(inertia[0], inertia[1])
    b_xy = np.max(np.maximum(np.abs(B[:, 1]), np.abs(B[:, 2])))
    b_z = np.max(np.abs(B[:, 3]))
    # |tau_x| + |tau_y| <= sqrt(2) j_xy |alpha_xy|; gyroscopic yaw torque
    # |(J_y - J_x) w_x w_y| <= |J_y - J_x| |w_xy|^2 / 2.
    torque_term = np.sqrt(2.0) * b_xy * j_xy * np.sqrt(ang2 + 1e-12) + b_z * abs(inertia[1] - inertia[0]) * rate2 / 2
    hover_share = model.mass_kg * c * B[0, 0]
    return {
        "collective_acc": c,
        "z_body": z,
        "rate_xy2": rate2,
        "angular_acc_xy2": ang2,
        "rotor_upper": hover_share + torque_term,
        "rotor_lower": hover_share - torque_term,
        "z_d": z_d,
        "z_dd": z_dd,
    }


def transported_frame_inputs(model: QuadrotorModel, acc, jerk, snap, x0=None) -> dict:
    """Exact body rates and rotor thrusts along densely sampled flat outputs
    (N, 3) for the frame carried along the thrust axis without spin (w_z = 0),
    starting from heading x0 (default world x).  The samples must be dense
    (the frame is propagated from one sample to the next)."""
    b = transport_bounds(model, acc, jerk, snap)
    z, z_d, z_dd = b["z_body"], b["z_d"], b["z_dd"]
    x = np.zeros_like(z)
    prev = np.array([1.0, 0.0, 0.0]) if x0 is None else np.asarray(x0, dtype=float)
    for i in range(len(z)):
        v = prev - (prev @ z[i]) * z[i]
        prev = v / np.linalg.norm(v)
        x[i] = prev
    y = _cross(z, x)
    omega = np.stack([-_dot(y, z_d), _dot(x, z_d), np.zeros(len(z))], axis=-1)
    alpha = np.stack([-_dot(y, z_dd), _dot(x, z_dd), np.zeros(len(z))], axis=-1)
    inertia = np.asarray(model.inertia, dtype=float)
    torque = inertia * alpha + _cross(omega, inertia * omega)
    wrench = np.concatenate([(model.mass_kg * b["collective_acc"])[:, None], torque], axis=-1)
    rotor = wrench @ np.linalg.inv(model.allocation()).T
    return {
        "collective_acc": b["collective_acc"],
        "z_body": z,
        "x_body": x,
        "body_rates": omega,
        "angular_acc": alpha,
        "rotor_thrusts": rotor,
        "yaw": np.arctan2(x[:, 1], x[:, 0]),
    }


def fixed_heading_inputs(model: QuadrotorModel, acc, jerk, snap, x_ref) -> dict:
    """Rotor thrusts and body rates of the non-spinning vehicle when its body
    x axis at this instant is known approximately, as `x_ref` (..., 3): the
    frame is x = x_ref projected normal to the thrust axis, w_z = 0.  Used
    to tighten the racing constraints once a previous solution fixed the
    heading history; complex-step safe."""
    b = transport_bounds(model, acc, jerk, snap)
    z, z_d, z_dd = b["z_body"], b["z_d"], b["z_dd"]
    x = x_ref - _dot(x_ref, z)[..., None] * z
    x = x / np.sqrt(_dot(x, x))[..., None]
    y = _cross(z, x)
    w1, w2 = -_dot(y, z_d), _dot(x, z_d)
    a1, a2 = -_dot(y, z_dd), _dot(x, z_dd)
    J = np.asarray(model.inertia, dtype=float)
    torque = np.stack([J[0] * a1, J[1] * a2, (J[1] - J[0]) * w1 * w2], axis=-1)
    wrench = np.concatenate([(model.mass_kg * b["collective_acc"])[..., None], torque], axis=-1)
    rotor = wrench @ np.linalg.inv(model.allocation()).T
    return {"rotor_thrusts": rotor, "body_rates": np.stack([w1, w2], axis=-1),
            "collective_acc": b["collective_acc"]}
