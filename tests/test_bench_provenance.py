"""Every bench JSON says where it came from (analysis/provenance.py), and a
bench without its reference data stops instead of reporting on fewer cases."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "analysis"))

import provenance  # noqa: E402

# A bench that still writes its own provenance fields instead of
# analysis/provenance.py's record.
OWN_FIELDS = {"bench_montecarlo.py"}


def test_record_names_commit_date_load_and_command():
    record = provenance.finish(provenance.start(["analysis/bench_x.py", "--out", "x y.json"]))
    assert re.fullmatch(r"[0-9a-f]{40}", record["git_commit"] or "0" * 40)
    assert record["date_utc"].endswith("+00:00")
    assert len(record["load_average_at_start"]) == 3 and len(record["load_average_at_end"]) == 3
    assert record["command"] == "python analysis/bench_x.py --out 'x y.json'"
    assert record["wall_s"] >= 0 and not any(k.startswith("_") for k in record)


def test_missing_reference_data_exits_2_naming_it(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        provenance.require(tmp_path / "absent.yaml", "TOGT race track")
    assert exc.value.code == 2
    assert "TOGT race track not found at" in capsys.readouterr().err


def test_every_bench_records_provenance():
    missing = [p.name for p in sorted((REPO / "analysis").glob("bench_*.py"))
               if p.name not in OWN_FIELDS and "finish(prov)" not in p.read_text()
               and "def main" in p.read_text()]
    assert not missing, f"benches that write no provenance: {missing}"


def test_bench_planner_without_togt_data_fails_loudly(tmp_path):
    run = subprocess.run([sys.executable, str(REPO / "analysis" / "bench_planner.py"), "--out", str(tmp_path / "p.json"),
                          "--togt", str(tmp_path / "no_togt")], capture_output=True, text=True, timeout=300)
    assert run.returncode == 2, run.stderr[-2000:]
    assert "TOGT race track" in run.stderr and not (tmp_path / "p.json").exists()
