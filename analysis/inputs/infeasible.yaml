# Written by build_corpus.py; see its docstring.
- id: infeasible.piece_too_short
  category: infeasible
  expect_exit: 3
  argv:
  - plan-tour
  - --waypoints
  - '{dir}/w.yaml'
  - --out_dir
  - '{dir}/o'
  - --scenario_text
  - '{planning: {solver: {max_piece_s: 0.5}}}'
  files:
    w.yaml: '- {position: [1.5, 1.5, 1.5], yaw_deg: 0}

      - {position: [3.5, 2.5, 1.5], yaw_deg: 180}

      '
  stderr_has: planner
- id: infeasible.piece_too_short_auto
  category: infeasible
  expect_exit: 3
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/o'
  - --scenario_text
  - '{planning: {solver: {max_piece_s: 0.3}}}'
  stderr_has: planner
