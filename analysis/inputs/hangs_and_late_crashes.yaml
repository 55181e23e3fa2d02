# Written by build_corpus.py; see its docstring.
- id: hang.0
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {scan: {walking_speed_mps: 0}}}'
  stderr_has: walking_speed_mps
- id: hang.1
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {scan: {walking_speed_mps: -0.5}}}'
  stderr_has: walking_speed_mps
- id: hang.2
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {scan: {rate_hz: -10}}}'
  stderr_has: rate_hz
- id: hang.3
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {scan: {rate_hz: 0}}}'
  stderr_has: rate_hz
- id: hang.4
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {scan: {rate_hz: 100000}}}'
  stderr_has: rate_hz
- id: hang.5
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {scan: {lidar_every_s: 0}}}'
  stderr_has: lidar_every_s
- id: hang.6
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{planning: {limits: {speed_max_mps: 0.0001}}}'
  stderr_has: speed_max_mps
- id: hang.7
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{planning: {limits: {acc_max_mps2: 1e-9}}}'
  stderr_has: acc_max_mps2
- id: hang.8
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{planning: {limits: {yaw_rate_max_deg_s: 0.01}}}'
  stderr_has: yaw_rate_max_deg_s
- id: hang.9
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {iterations: 100000000}}'
  stderr_has: iterations
- id: hang.10
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {candidates: 10000000}}'
  stderr_has: candidates
- id: hang.11
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{render: {width: 100000, height: 100000}}'
  stderr_has: render.width
- id: hang.12
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{execution: {footage_fps: 0}}'
  stderr_has: footage_fps
- id: hang.13
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{execution: {footage_fps: -30}}'
  stderr_has: footage_fps
- id: hang.14
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{control: {control_period_s: 0}}'
  stderr_has: control_period_s
- id: hang.15
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{execution: {settle_s: -100}}'
  stderr_has: settle_s
- id: hang.16
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{execution: {settle_s: 1e9}}'
  stderr_has: settle_s
- id: hang.17
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{director: {chat_max_retries: -4}}'
  stderr_has: chat_max_retries
- id: hang.18
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{director: {num_waypoints: -2}}'
  stderr_has: num_waypoints
- id: hang.19
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{planning: {solver: {retries: -1}}}'
  stderr_has: retries
- id: hang.20
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{planning: {safety_margin_m: 100}}'
  stderr_has: safety_margin_m
- id: hang.21
  category: hang_or_late_crash
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{planning: {safety_margin_m: .nan}}'
  stderr_has: safety_margin_m
