import numpy as np
import pytest

from acdc_drake.core.vehicle import QuadrotorModel
from acdc_drake.planning.quadrotor import (
    flat_to_inputs,
    transport_bounds,
    transported_frame_inputs,
)


def _smooth_flat(t):
    """A smooth test trajectory and its derivatives (orders 0..4)."""
    w = np.array([1.3, 0.7, 2.1])
    A = np.array([3.0, 2.0, 1.5])
    out = []
    for k in range(5):
        # d^k/dt^k of A sin(w t)
        out.append(A * w**k * np.sin(w * t[:, None] + k * np.pi / 2))
    return out


def _rates_from_rotation(R, dt):
    Rd = np.gradient(R, dt, axis=0)
    W = np.einsum("tji,tjk->tik", R, Rd)
    return np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=-1)


@pytest.mark.parametrize("chart", ["zxy", "hopf"])
def test_body_rates_and_angular_acceleration_match_the_rotation(chart):
    m = QuadrotorModel()
    t = np.linspace(0, 2, 8001)
    dt = t[1] - t[0]
    d = _smooth_flat(t)
    yaw, yd, ydd = 0.3 * np.sin(t), 0.3 * np.cos(t), -0.3 * np.sin(t)
    r = flat_to_inputs(m, d[2], d[3], d[4], yaw, yd, ydd, chart=chart)
    z = r["z_body"]
    R = np.stack([r["x_body"], np.cross(z, r["x_body"]), z], axis=-1)
    assert np.allclose(np.einsum("tij,tik->tjk", R, R), np.eye(3), atol=1e-12)
    w_num = _rates_from_rotation(R, dt)
    assert np.abs(w_num - r["body_rates"])[5:-5].max() < 1e-5
    a_num = np.gradient(r["body_rates"], dt, axis=0)
    assert np.abs(a_num - r["angular_acc"])[5:-5].max() < 1e-4
    # Thrust balance: rotor thrusts reproduce mass * collective acceleration.
    assert np.allclose(r["rotor_thrusts"].sum(axis=1), m.mass_kg * r["collective_acc"])


def test_hover_splits_weight_evenly():
    m = QuadrotorModel()
    z3 = np.zeros((1, 3))
    r = flat_to_inputs(m, z3, z3, z3, np.zeros(1), np.zeros(1), np.zeros(1))
    assert np.allclose(r["rotor_thrusts"], m.mass_kg * m.gravity / 4)
    assert np.allclose(r["body_rates"], 0)


def test_transport_bounds_contain_the_exact_rotor_thrusts():
    m = QuadrotorModel()
    t = np.linspace(0, 2, 4001)
    d = _smooth_flat(t)
    exact = transported_frame_inputs(m, d[2], d[3], d[4])
    b = transport_bounds(m, d[2], d[3], d[4])
    assert np.all(exact["rotor_thrusts"].max(axis=1) <= b["rotor_upper"] + 1e-9)
    assert np.all(exact["rotor_thrusts"].min(axis=1) >= b["rotor_lower"] - 1e-9)
    assert np.allclose(np.linalg.norm(exact["body_rates"][:, :2], axis=1) ** 2, b["rate_xy2"])
    assert np.allclose(exact["body_rates"][:, 2], 0)


def test_complex_step_safety():
    """The flatness map runs on complex input (the planner differentiates it
    by complex step): derivative equals a central difference."""
    m = QuadrotorModel()
    rng = np.random.default_rng(0)
    a, j, s = rng.normal(size=(3, 5, 3))
    h = 1e-30
    zero = np.zeros(5)
    dj = np.zeros((5, 3)); dj[:, 1] = 1.0
    out_c = flat_to_inputs(m, a.astype(complex), j + 1j * h * dj, s.astype(complex), zero, zero, zero)
    e = 1e-6
    up = flat_to_inputs(m, a, j + e * dj, s, zero, zero, zero)["rotor_thrusts"]
    dn = flat_to_inputs(m, a, j - e * dj, s, zero, zero, zero)["rotor_thrusts"]
    assert np.allclose(out_c["rotor_thrusts"].imag / h, (up - dn) / (2 * e), rtol=1e-5, atol=1e-6)


def test_fixed_heading_inputs_match_the_transported_frame():
    from acdc_drake.planning.quadrotor import fixed_heading_inputs

    m = QuadrotorModel()
    t = np.linspace(0, 2, 4001)
    d = _smooth_flat(t)
    exact = transported_frame_inputs(m, d[2], d[3], d[4])
    approx = fixed_heading_inputs(m, d[2], d[3], d[4], exact["x_body"])
    assert np.allclose(approx["rotor_thrusts"], exact["rotor_thrusts"], atol=1e-9)
    assert np.allclose(approx["body_rates"], exact["body_rates"][:, :2], atol=1e-9)
