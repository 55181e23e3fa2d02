"""Draw the mission diagram of a scenario (Graphviz `dot` renders Drake's
GetGraphvizString).

    python analysis/make_mission_diagram.py --out analysis/figures/mission_diagram.svg

Builds `MakeMissionDiagram(scenario)` (nothing runs) and writes the SVG.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))


class _NoFootage:
    """Stands for the footage file: the drawing shows the camera, nothing is filmed."""

    def append_data(self, image):
        raise RuntimeError("nothing is filmed while drawing the diagram")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=str(REPO / "analysis/figures/mission_diagram.svg"))
    parser.add_argument("--scenario_text", default="{}")
    parser.add_argument("--max_depth", type=int, default=1)
    args = parser.parse_args()
    if shutil.which("dot") is None:
        print("graphviz `dot` is not installed (apt-get install graphviz)", file=sys.stderr)
        return 2
    from acdc_drake.mission import MakeMissionDiagram
    from acdc_drake.scenario import load_scenario

    diagram, _ = MakeMissionDiagram(load_scenario(scenario_text=args.scenario_text), footage=_NoFootage())
    dot = diagram.GetGraphvizString(max_depth=args.max_depth)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    svg = subprocess.run(["dot", "-Tsvg"], input=dot, capture_output=True, text=True, check=True).stdout
    out.write_text(svg)
    print(f"wrote {out} ({len(diagram.GetSystems())} systems)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
