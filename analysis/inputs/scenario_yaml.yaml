# Written by build_corpus.py; see its docstring.
- id: yaml.0
  category: yaml
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {iterations: 5}'
  stderr_has: malformed
- id: yaml.1
  category: yaml
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{a: [1, 2}'
  stderr_has: malformed
- id: yaml.2
  category: yaml
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - "refinement:\n\titerations: 5"
  stderr_has: malformed
- id: yaml.3
  category: yaml
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{refinement: {iterations: 5, iterations: 6}}'
  stderr_has: duplicate
- id: yaml.4
  category: yaml
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{scene: cottage, scene: restaurant}'
  stderr_has: duplicate
- id: yaml.5
  category: yaml
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{planning: {limits: {acc_max_mps2: 1.0}, limits: {speed_max_mps: 1.0}}}'
  stderr_has: duplicate
- id: yaml.6
  category: yaml
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '!!python/object/apply:os.system [''touch {dir}/pwned'']'
  stderr_has: malformed YAML
- id: yaml.7
  category: yaml
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{scene: !!python/name:os.system}'
  stderr_has: malformed YAML
- id: yaml.8
  category: yaml
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --description
  - a sofa
  - --frames
  - '5'
  - --out
  - '{dir}/heat.png'
  - --scenario_text
  - '[1, 2, 3]'
  stderr_has: mapping
- id: yaml.9
  category: yaml
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - just words
  stderr_has: mapping
- id: yaml.10
  category: yaml
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '42'
  stderr_has: mapping
- id: yaml.11
  category: yaml
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{a: &a [1,1,1,1,1,1,1,1,1,1], b: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a], c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b], d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c],
    e: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d], f: [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]}'
  stderr_has: nodes
- id: yaml.12
  category: yaml
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{prompt: "unterminated}'
  stderr_has: malformed
- id: yaml.13
  category: yaml
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{? [a, b] : c}'
  stderr_has: scenario
- id: yaml12.0
  category: yaml12_numbers
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{planning: {solver: {smoothness_weight: 1e-3}}, refinement: {iterations: -1}}'
  stderr_has: refinement.iterations
- id: yaml12.1
  category: yaml12_numbers
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {kernel: {eps: 1e-6}}, render: {width: 1}}'
  stderr_has: render.width
- id: yaml12.2
  category: yaml12_numbers
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{control: {osqp_eps: 1E-4, horizon_steps: 0}}'
  stderr_has: control.horizon_steps
- id: yaml12.3
  category: yaml12_numbers
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --description
  - a sofa
  - --frames
  - '5'
  - --out
  - '{dir}/heat.png'
  - --scenario_text
  - '{planning: {solver: {tolerance: 1e-6, retries: -2}}}'
  stderr_has: planning.solver.retries
- id: yaml12.4
  category: yaml12_numbers
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {sfm: {peak_threshold: 2e-3}, min_frames: 1}}'
  stderr_has: reconstruction.min_frames
- id: repeated_scenario_text
  category: repeated_flag
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {iterations: 5}}'
  - --scenario_text
  - '{refinement: {iterations: -5}}'
  stderr_has: refinement.iterations
- id: repeated_scenario_text_first_bad
  category: repeated_flag
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{render: {height: 0}}'
  - --scenario_text
  - '{refinement: {iterations: 5}}'
  stderr_has: render.height
