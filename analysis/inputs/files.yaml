# Written by build_corpus.py; see its docstring.
- id: file.scenario_missing
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/nope.yaml'
  stderr_has: --scenario_file
- id: file.scenario_is_dir
  category: file
  expect_exit: 2
  argv:
  - scan
  - --scenario_file
  - '{dir}'
  stderr_has: --scenario_file
- id: file.scenario_not_utf8
  category: file
  expect_exit: 2
  argv:
  - render
  - --scenario_file
  - '{dir}/s.yaml'
  - --pose
  - 2,2,1.5,0
  - --out
  - '{dir}/v.png'
  files:
    s.yaml: hex:64656661756c743a0a202070726f6d70743a20636166e90a
  stderr_has: UTF-8
- id: file.scenario_empty
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: ''
  stderr_has: mapping
- id: file.scenario_list
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: '- a

      - b

      '
  stderr_has: mapping
- id: file.scenario_binary
  category: file
  expect_exit: 2
  argv:
  - scan
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: hex:00ff10fe7f80
- id: file.scenario_name_missing
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{repo}/scenarios/default.yaml'
  - --scenario_name
  - kitchen
  stderr_has: --scenario_name
- id: file.scenario_several_no_name
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: 'a: {scene: cottage}

      b: {scene: luxury}

      '
  stderr_has: --scenario_name
- id: file.scenario_nested_unknown
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: "x:\n  refinement:\n    kernel:\n      eps2: 1\n"
  stderr_has: refinement.kernel.eps2
- id: file.scenario_duplicate_key
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: "x:\n  scene: cottage\n  scene: luxury\n"
  stderr_has: duplicate
- id: file.scenario_tabs
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: "x:\n\tscene: cottage\n"
  stderr_has: malformed
- id: file.scenario_python_tag
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: 'x: !!python/object/apply:os.system [''touch pwned'']

      '
  stderr_has: malformed
- id: file.scenario_value_bad
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_file
  - '{dir}/s.yaml'
  files:
    s.yaml: "x:\n  reconstruction:\n    scan:\n      walking_speed_mps: 0\n"
  stderr_has: walking_speed_mps
- id: file.vehicle_malformed
  category: file
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --vehicle
  - '{dir}/v.yaml'
  - --out_dir
  - '{dir}/f'
  files:
    v.yaml: 'mass_kg: [1,

      '
- id: file.vehicle_nan
  category: file
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --vehicle
  - '{dir}/v.yaml'
  - --out_dir
  - '{dir}/f'
  files:
    v.yaml: 'mass_kg: .nan

      '
- id: file.vehicle_weak
  category: file
  expect_exit: 2
  argv:
  - run
  - --scenario_text
  - '{planning: {vehicle: ''{dir}/v.yaml''}}'
  files:
    v.yaml: 'rotor_thrust_max_n: 1.65

      '
  stderr_has: planning.vehicle
- id: file.vehicle_slow_turn
  category: file
  expect_exit: 2
  argv:
  - plan-tour
  - --scenario_text
  - '{planning: {vehicle: ''{dir}/v.yaml''}}'
  - --out_dir
  - '{dir}/o'
  files:
    v.yaml: 'body_rate_max_rad_s: [0.01, 0.01, 0.01]

      '
  stderr_has: body_rate
- id: file.vehicle_inertia_nan
  category: file
  expect_exit: 2
  argv:
  - fly
  - --scenario_text
  - '{control: {vehicle: {vehicle: ''{dir}/v.yaml''}}}'
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/f'
  files:
    v.yaml: 'inertia_kgm2: [.nan, 0.002, 0.003]

      '
  stderr_has: inertia
- id: file.vehicle_unknown_key
  category: file
  expect_exit: 2
  argv:
  - fly
  - --vehicle
  - '{dir}/v.yaml'
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/f'
  files:
    v.yaml: 'masss_kg: 1.0

      '
