import numpy as np
import pytest

from acdc_drake.planning.yaw import YawSpline, unwrap_yaws


def test_unwrap_takes_the_short_way_round():
    y = unwrap_yaws(np.radians([179.0, -179.0, 170.0]))
    assert np.degrees(y[1] - y[0]) == pytest.approx(2.0)
    assert np.degrees(y[2] - y[1]) == pytest.approx(-11.0)


def test_spline_is_c2_and_interpolates_at_rest():
    times = np.array([0.0, 1.5, 2.0, 4.0, 5.5])
    yaws = unwrap_yaws(np.radians([170.0, -170.0, -100.0, 20.0, 0.0]))
    s = YawSpline(times, yaws)
    assert np.allclose(s.evaluate(times), yaws)
    assert s.evaluate(np.array([0.0, 5.5]), 1) == pytest.approx([0.0, 0.0], abs=1e-12)
    eps = 1e-7
    for tk in times[1:-1]:
        for order in (0, 1, 2):
            left, right = s.evaluate(np.array([tk - eps, tk + eps]), order)
            assert left == pytest.approx(right, abs=1e-4)
    # The wrap from 170 to -170 deg is a 20 deg turn, not 340.
    assert abs(yaws[1] - yaws[0]) == pytest.approx(np.radians(20.0))


def test_peak_rate_matches_dense_sampling():
    s = YawSpline(np.array([0.0, 1.0, 3.0, 3.5]), np.array([0.0, 1.0, -0.5, 0.2]))
    t = np.linspace(0, 3.5, 200001)
    assert s.peak_rate() == pytest.approx(np.abs(s.evaluate(t, 1)).max(), rel=1e-6)


def test_drake_trajectory_matches():
    s = YawSpline(np.array([0.0, 1.0, 3.0]), np.array([0.0, 1.0, -0.5]))
    pp = s.to_piecewise_polynomial()
    for t in (0.3, 1.7, 2.9):
        assert pp.value(t)[0, 0] == pytest.approx(s.evaluate(np.array([t]))[0])
        assert pp.EvalDerivative(t, 2)[0, 0] == pytest.approx(s.evaluate(np.array([t]), 2)[0])
