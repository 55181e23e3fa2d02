# Written by build_corpus.py; see its docstring.
- id: nonfinite.reconstruction.scan.rate_hz
  category: nonfinite
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {scan: {rate_hz: .nan}}}'
  stderr_has: reconstruction.scan.rate_hz
- id: nonfinite.reconstruction.scan.walking_speed_mps
  category: nonfinite
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {scan: {walking_speed_mps: .inf}}}'
  stderr_has: reconstruction.scan.walking_speed_mps
- id: nonfinite.reconstruction.scan.room_pan_s
  category: nonfinite
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{reconstruction: {scan: {room_pan_s: -.inf}}}'
  stderr_has: reconstruction.scan.room_pan_s
- id: nonfinite.reconstruction.odometry.scale_error
  category: nonfinite
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{reconstruction: {odometry: {scale_error: .NaN}}}'
  stderr_has: reconstruction.odometry.scale_error
- id: nonfinite.reconstruction.sfm.peak_threshold
  category: nonfinite
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {sfm: {peak_threshold: .nan}}}'
  stderr_has: reconstruction.sfm.peak_threshold
- id: nonfinite.reconstruction.map.max_depth_m
  category: nonfinite
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{reconstruction: {map: {max_depth_m: .inf}}}'
  stderr_has: reconstruction.map.max_depth_m
- id: nonfinite.refinement.trust_radius_m
  category: nonfinite
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {trust_radius_m: -.inf}}'
  stderr_has: refinement.trust_radius_m
- id: nonfinite.refinement.z_min_m
  category: nonfinite
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{refinement: {z_min_m: .NaN}}'
  stderr_has: refinement.z_min_m
- id: nonfinite.refinement.kernel.eps
  category: nonfinite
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
  - '{refinement: {kernel: {eps: .nan}}}'
  stderr_has: refinement.kernel.eps
- id: nonfinite.refinement.oracle.text_weight
  category: nonfinite
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {oracle: {text_weight: .inf}}}'
  stderr_has: refinement.oracle.text_weight
- id: nonfinite.refinement.oracle.noise_temperature
  category: nonfinite
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {oracle: {noise_temperature: -.inf}}}'
  stderr_has: refinement.oracle.noise_temperature
- id: nonfinite.planning.safety_margin_m
  category: nonfinite
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{planning: {safety_margin_m: .NaN}}'
  stderr_has: planning.safety_margin_m
- id: nonfinite.planning.limits.acc_max_mps2
  category: nonfinite
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{planning: {limits: {acc_max_mps2: .nan}}}'
  stderr_has: planning.limits.acc_max_mps2
- id: nonfinite.planning.limits.speed_max_mps
  category: nonfinite
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{planning: {limits: {speed_max_mps: .inf}}}'
  stderr_has: planning.limits.speed_max_mps
- id: nonfinite.planning.solver.smoothness_weight
  category: nonfinite
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{planning: {solver: {smoothness_weight: -.inf}}}'
  stderr_has: planning.solver.smoothness_weight
- id: nonfinite.planning.clearance_weight
  category: nonfinite
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{planning: {clearance_weight: .NaN}}'
  stderr_has: planning.clearance_weight
- id: nonfinite.control.control_period_s
  category: nonfinite
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{control: {control_period_s: .nan}}'
  stderr_has: control.control_period_s
- id: nonfinite.control.weights.contour
  category: nonfinite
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
  - '{control: {weights: {contour: .inf}}}'
  stderr_has: control.weights.contour
- id: nonfinite.control.osqp_eps
  category: nonfinite
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{control: {osqp_eps: -.inf}}'
  stderr_has: control.osqp_eps
- id: nonfinite.control.floor_z_m
  category: nonfinite
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{control: {floor_z_m: .NaN}}'
  stderr_has: control.floor_z_m
- id: nonfinite.execution.footage_fps
  category: nonfinite
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{execution: {footage_fps: .nan}}'
  stderr_has: execution.footage_fps
- id: nonfinite.execution.settle_s
  category: nonfinite
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{execution: {settle_s: .inf}}'
  stderr_has: execution.settle_s
- id: nonfinite.execution.camera_pitch_deg
  category: nonfinite
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{execution: {camera_pitch_deg: -.inf}}'
  stderr_has: execution.camera_pitch_deg
- id: nonfinite.execution.hardware.latency_s
  category: nonfinite
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{execution: {hardware: {latency_s: .NaN}}}'
  stderr_has: execution.hardware.latency_s
- id: nonfinite.execution.hardware.gust_peak_speed_m_s
  category: nonfinite
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{execution: {hardware: {gust_peak_speed_m_s: .nan}}}'
  stderr_has: execution.hardware.gust_peak_speed_m_s
- id: nonfinite.render.fov_x_deg
  category: nonfinite
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{render: {fov_x_deg: .inf}}'
  stderr_has: render.fov_x_deg
- id: nonfinite.scene_config.voxel_size_m
  category: nonfinite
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
  - '{scene_config: {voxel_size_m: -.inf}}'
  stderr_has: scene_config.voxel_size_m
- id: nonfinite.director.chat_timeout_s
  category: nonfinite
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{director: {chat_timeout_s: .NaN}}'
  stderr_has: director.chat_timeout_s
- id: nonfinite.perception.top_k
  category: nonfinite
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{perception: {top_k: .nan}}'
  stderr_has: top_k
- id: nonfinite.list_item
  category: nonfinite
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{execution: {hardware: {thrust_map_gain: [1.0, .nan, 1.0, 1.0]}}}'
  stderr_has: thrust_map_gain[1]
- id: nonfinite.lidar_pitch
  category: nonfinite
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{reconstruction: {scan: {lidar_pitches_deg: [.inf]}}}'
