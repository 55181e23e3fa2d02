# Written by build_corpus.py; see its docstring.
- id: type.0
  category: wrong_type
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{refinement: {iterations: many}}'
  stderr_has: refinement.iterations
- id: type.1
  category: wrong_type
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {iterations: 10.5}}'
  stderr_has: refinement.iterations
- id: type.2
  category: wrong_type
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{refinement: {iterations: true}}'
  stderr_has: refinement.iterations
- id: type.3
  category: wrong_type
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
  - '{refinement: {iterations: [10]}}'
  stderr_has: refinement.iterations
- id: type.4
  category: wrong_type
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: 5}'
  stderr_has: refinement
- id: type.5
  category: wrong_type
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{render: {width: ''640''}}'
  stderr_has: render.width
- id: type.6
  category: wrong_type
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{prompt: 42}'
  stderr_has: prompt
- id: type.7
  category: wrong_type
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{prompt: [a, b]}'
  stderr_has: prompt
- id: type.8
  category: wrong_type
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{prompt: null}'
  stderr_has: prompt
- id: type.9
  category: wrong_type
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{scene_config: {seed: 1.5}}'
  stderr_has: scene_config.seed
- id: type.10
  category: wrong_type
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{scene_config: {seed: abc}}'
  stderr_has: scene_config.seed
- id: type.11
  category: wrong_type
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{visualization: {meshcat: 2}}'
  stderr_has: visualization.meshcat
- id: type.12
  category: wrong_type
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
  - '{execution: {hardware: {inertia_scale: 1.0}}}'
  stderr_has: inertia_scale
- id: type.13
  category: wrong_type
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{execution: {hardware: {thrust_map_gain: [a, b, c, d]}}}'
  stderr_has: thrust_map_gain[0]
- id: type.14
  category: wrong_type
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {scan: {lidar_yaw_offsets_deg: {a: 1}}}}'
  stderr_has: lidar_yaw_offsets_deg
- id: type.15
  category: wrong_type
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{output_dir: 5}'
  stderr_has: output_dir
- id: type.16
  category: wrong_type
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{director: {chat_api_key: [sk-typo-key-123456]}}'
  stderr_has: chat_api_key
- id: type.17
  category: wrong_type
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{planning: {limits: [1, 2]}}'
  stderr_has: planning.limits
- id: type.18
  category: wrong_type
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{control: {weights: {contour: ''300''}}}'
  stderr_has: control.weights.contour
- id: type.19
  category: wrong_type
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{random_seed: -1}'
  stderr_has: random_seed
- id: type.20
  category: wrong_type
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{random_seed: 99999999999}'
  stderr_has: random_seed
- id: unknown_key.0
  category: unknown_key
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
  - '{scenes: cottage}'
  stderr_has: unknown key
- id: unknown_key.1
  category: unknown_key
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {iteration: 10}}'
  stderr_has: unknown key
- id: unknown_key.2
  category: unknown_key
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {kernel: {lengthscale: 1}}}'
  stderr_has: unknown key
- id: unknown_key.3
  category: unknown_key
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{planning: {limits: {speed_max: 1}}}'
  stderr_has: unknown key
- id: unknown_key.4
  category: unknown_key
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{control: {weights: {contouring: 1}}}'
  stderr_has: unknown key
- id: unknown_key.5
  category: unknown_key
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {scan: {speed: 1}}}'
  stderr_has: unknown key
- id: unknown_key.6
  category: unknown_key
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{execution: {hardware: {mass: 1}}}'
  stderr_has: unknown key
- id: unknown_key.7
  category: unknown_key
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{director: {model: x}}'
  stderr_has: unknown key
- id: unknown_key.8
  category: unknown_key
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{1: 2}'
  stderr_has: unknown key
- id: unknown_key.9
  category: unknown_key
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
  - '{refinement: {iterations:5}}'
  stderr_has: unknown key
