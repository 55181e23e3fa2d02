import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.planning.quadrotor import load_cpc_quadrotor
from acdc_drake.planning.racetrack import load_race_track, rotation_rpy_deg
from acdc_drake.planning.sets import Ball


def test_seven_gate_track_reads_every_gate_shape(togt_dir):
    track = load_race_track(togt_dir / "race_uzh_7g_multiprisma.yaml")
    assert [g.kind for g in track.gates] == ["TrianglePrisma", "RectanglePrisma", "PentagonPrisma",
                                             "RectanglePrisma", "RectanglePrisma", "HexagonPrisma", "SingleBall"]
    assert [len(g.crossings) for g in track.gates] == [1, 1, 3, 1, 1, 1, 1]  # tunnel: in, midpoint, out
    assert [len(g.crossings[0].b) for g in track.gates[:6]] == [3, 4, 5, 4, 4, 6]
    tunnel = track.gates[2]
    entry, exit_ = tunnel.crossings[0].center, tunnel.crossings[-1].center
    assert np.linalg.norm(entry - exit_) == pytest.approx(16.0)
    assert np.allclose(0.5 * (entry + exit_), [9.2, -4.0, 1.2])
    assert tunnel.tunnel.contains(np.array([[9.2, -4.0, 1.2]]))[0]
    # Gate planes are vertical (rpy pitch -90 deg puts the normal horizontal).
    for g in track.gates[:6]:
        assert abs(g.crossings[0].A_eq[0, 2]) < 1e-12
    assert isinstance(track.gates[6].crossings[0], Ball) and track.gates[6].crossings[0].radius == 0.3


def test_19_waypoint_track_and_cpc_quad(togt_dir):
    track = load_race_track(togt_dir / "race_uzh_19wp.yaml")
    assert len(track.gates) == 19 and all(isinstance(g.crossings[0], Ball) for g in track.gates)
    model, limits = load_cpc_quadrotor(togt_dir / "cpc_quad.yaml")
    assert model.mass_kg == 0.85 and limits["thrust_max_N"] == 6.879
    assert limits["omega_max"] == [15.0, 15.0, 3.0]
    A = model.allocation()
    assert np.allclose(np.abs(A[1:3]), 0.15 * np.sin(np.radians(45)))


def test_rpy_convention_is_z_y_x():
    R = rotation_rpy_deg([0.0, -90.0, 0.0])
    assert np.allclose(R @ [0, 0, 1], [-1, 0, 0])  # gate normal horizontal
    assert np.allclose(R @ [1, 0, 0], [0, 0, 1])  # polygon "height" axis up


def test_unknown_gate_type_is_an_input_error(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("initState: {pos: [0, 0, 1]}\nendState: {pos: [1, 0, 1]}\norders: [G1]\n"
                 "G1: {type: 'StarPrisma', position: [0, 0, 1]}\n")
    with pytest.raises(AcdcInputError, match="StarPrisma"):
        load_race_track(f)


def test_race_problem_gives_the_rest_segments_a_ramp_piece(togt_dir):
    from acdc_drake.planning.race import race_problem

    track = load_race_track(togt_dir / "race_uzh_19wp.yaml")
    problem, crossing_knots = race_problem(track, pieces_per_segment=1, rest_segment_pieces=2)
    # 20 segments, the first and the last split in two.
    assert problem.num_pieces == 22
    assert crossing_knots[0] == 2 and crossing_knots[-1] == 20
    assert problem.knot_sets[1] == [] and problem.knot_sets[21] == []
    for knot, gate in zip(crossing_knots, track.gates):
        assert problem.knot_sets[knot] == gate.crossings
    single, knots1 = race_problem(track, pieces_per_segment=1, rest_segment_pieces=1)
    assert single.num_pieces == 20 and knots1 == list(range(1, 20))
