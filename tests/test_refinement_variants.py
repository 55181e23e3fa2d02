"""analysis/refinement_variants.py reads both layouts of the robustness
bench's JSON and tabulates setting, outcome and commit."""

import json
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "analysis"))

import refinement_variants  # noqa: E402

KERNEL = {"trans_lengthscale_m": 1.0, "rot_lengthscale_deg": 45.0, "outputscale": 16.0}


def _older_layout(trust_rot_deg: float) -> dict:
    seed0 = {"final_cos": [0.97, 0.96, 0.90], "iters_to_0_95": [10, 30, None],
             "final_pos_err_m": [0.1, 0.15, 0.9], "final_yaw_err_deg": [2.0, 3.0, 40.0]}
    seed1 = {"final_cos": [0.97, 0.91, 0.96], "iters_to_0_95": [20, None, 50],
             "final_pos_err_m": [0.1, 0.5, 0.2], "final_yaw_err_deg": [1.0, 20.0, 5.0]}
    return {"part1": {"room": "living_room", "target_rule": "open", "embedding_stages": ["stage1", "stage2", "head"],
                      "embedding_grids": [1, 2, 4], "render_size": [288, 224],
                      "trust_region": {"radius_m": 1.0, "rot_deg": trust_rot_deg}, "kernel": KERNEL,
                      "max_offset_m": 1.0, "render_supersample": 2, "initial_yaw_err_deg": [76.2, 32.3, 150.0],
                      **seed0, "other_refinement_seeds": {"1": seed1}}}


def _current_layout() -> dict:
    runs = [{"target": "open", "algorithm": "ours", "refine_seed": 0, "initial_yaw_err_deg": y, "final_cos": c,
             "iters_to_0_95": i, "final_pos_err_m": 0.1, "final_yaw_err_deg": 2.0}
            for y, c, i in ((76.2, 0.97, 12), (32.3, 0.96, 8), (150.0, 0.9, None))]
    config = {"algorithm": "local_global", "iterations": 100, "candidates": 64,
              "trust_region": {"radius_m": 1.0, "rot_deg": 90.0, "shrink_per_win": 1.0},
              "local": {"schedule": "lose_shift", "every": 2}, "stop_after_unchanged": 30, "max_offset_m": 1.0,
              "render_supersample": 2, "evidence_fit_every": 0, "kernel": KERNEL}
    return {"room": "living_room", "embedding_stages": ["stage1", "stage2", "head"], "embedding_grids": [1, 2, 4],
            "render_size": [288, 224], "configs": {"ours": config}, "study": {"open": {}}, "runs": runs,
            "provenance": {"git_commit": "0123456789abcdef0123456789abcdef01234567"}}


def test_table_rows_name_setting_outcome_and_commit(tmp_path):
    (tmp_path / "rot30.json").write_text(json.dumps(_older_layout(30.0)))
    (tmp_path / "local.json").write_text(json.dumps(_current_layout()))
    out = tmp_path / "table.md"
    assert refinement_variants.main([str(tmp_path), "--out", str(out)]) == 0
    rows = {line.split(" | ")[-2]: line for line in out.read_text().splitlines() if line.startswith("| ")
            and line.endswith("|") and ".json" in line}
    older = rows["rot30.json"]
    # 4 of 6 runs reach 0.95 (2 at seed 0, 2 at seed 1); median of 10, 20, 30, 50, inf, inf is 40.
    assert "| trust_rot_deg 30.0 |" in older and "| 4/6 (2/2) |" in older and "| 40 |" in older
    assert "no early stop" in older and older.endswith("| unknown |")
    current = rows["local.json"]
    assert current.startswith("| local.every 2 |") and "| 2/3 (2) |" in current and "| 12 |" in current
    assert current.endswith("| 0123456 |")
    # Both used the same starts.
    assert older.split(" | ")[3] == current.split(" | ")[3] == "A"
    assert "## Trust region" in out.read_text() and "## Local end game" in out.read_text()


def test_no_inputs_is_an_error(tmp_path, capsys):
    assert refinement_variants.main(["--out", str(tmp_path / "t.md")]) == 2
    assert "no inputs" in capsys.readouterr().err
