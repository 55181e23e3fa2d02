# Written by build_corpus.py; see its docstring.
- id: cross.0
  category: cross_field
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {z_min_m: 2.0, z_max_m: 1.0}}'
  stderr_has: z_min_m
- id: cross.1
  category: cross_field
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{refinement: {z_min_m: 1.5, z_max_m: 1.5}}'
  stderr_has: z_min_m
- id: cross.2
  category: cross_field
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
  - '{reconstruction: {scan: {head_height_min_m: 1.9, head_height_max_m: 1.2}}}'
  stderr_has: head_height_min_m
- id: cross.3
  category: cross_field
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {oracle: {eye_level_min_m: 2.0, eye_level_max_m: 1.0}}}'
  stderr_has: eye_level_min_m
- id: cross.4
  category: cross_field
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {trust_radius_m: 0.3, trust_radius_min_m: 0.6}}'
  stderr_has: trust_radius_min_m
- id: cross.5
  category: cross_field
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{refinement: {trust_rot_deg: 20, trust_rot_min_deg: 40}}'
  stderr_has: trust_rot_min_deg
- id: cross.6
  category: cross_field
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{planning: {safety_margin_m: 0.45}}'
  stderr_has: doorway
- id: cross.7
  category: cross_field
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{planning: {safety_margin_m: 0.34}}'
  stderr_has: doorway
- id: cross.8
  category: cross_field
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{planning: {safety_margin_m: 0.3}, scene_config: {voxel_size_m: 0.2}}'
  stderr_has: doorway
- id: cross.9
  category: cross_field
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{planning: {safety_margin_m: 0.1}}'
  stderr_has: collision radius
- id: cross.10
  category: cross_field
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{planning: {safety_margin_m: 0.0}}'
  stderr_has: collision radius
- id: cross.11
  category: cross_field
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
  - '{planning: {solver: {min_piece_s: 5.0, max_piece_s: 1.0}}}'
  stderr_has: min_piece_s
- id: cross.12
  category: cross_field
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{control: {control_period_s: 0.08, horizon_step_s: 0.05}}'
  stderr_has: control_period_s
- id: cross.13
  category: cross_field
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{director: {num_waypoints: 12, max_waypoints: 5}}'
  stderr_has: num_waypoints
- id: cross.14
  category: cross_field
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{refinement: {evidence_fit: {outputscale_bounds: [50.0, 0.1]}}}'
  stderr_has: outputscale_bounds
- id: cross.15
  category: cross_field
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{refinement: {evidence_fit: {trans_lengthscale_bounds_m: [1.0, 1.0]}}}'
  stderr_has: trans_lengthscale_bounds_m
- id: cross.16
  category: cross_field
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {map: {tsdf_voxel_m: 0.2, tsdf_truncation_m: 0.1}}}'
  stderr_has: tsdf_voxel_m
