# Written by build_corpus.py; see its docstring.
- id: range.random_seed
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{random_seed: -1}'
  stderr_has: random_seed
- id: range.scene_config.seed
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{scene_config: {seed: -1}}'
  stderr_has: scene_config.seed
- id: range.scene_config.voxel_size_m
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{scene_config: {voxel_size_m: -0.99}}'
  stderr_has: scene_config.voxel_size_m
- id: range.render.width
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{render: {width: 15}}'
  stderr_has: render.width
- id: range.render.height
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{render: {height: 15}}'
  stderr_has: render.height
- id: range.render.fov_x_deg
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{render: {fov_x_deg: 4.0}}'
  stderr_has: render.fov_x_deg
- id: range.reconstruction.scan.rate_hz
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{reconstruction: {scan: {rate_hz: 0.0}}}'
  stderr_has: reconstruction.scan.rate_hz
- id: range.reconstruction.scan.walking_speed_mps
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{reconstruction: {scan: {walking_speed_mps: -0.975}}}'
  stderr_has: reconstruction.scan.walking_speed_mps
- id: range.reconstruction.scan.head_height_min_m
  category: range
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
  - '{reconstruction: {scan: {head_height_min_m: -0.85}}}'
  stderr_has: reconstruction.scan.head_height_min_m
- id: range.reconstruction.scan.head_height_max_m
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {scan: {head_height_max_m: -0.85}}}'
  stderr_has: reconstruction.scan.head_height_max_m
- id: range.reconstruction.scan.path_clearance_m
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {scan: {path_clearance_m: -1.0}}}'
  stderr_has: reconstruction.scan.path_clearance_m
- id: range.reconstruction.scan.look_around_deg
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{reconstruction: {scan: {look_around_deg: -1.0}}}'
  stderr_has: reconstruction.scan.look_around_deg
- id: range.reconstruction.scan.look_around_period_s
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{reconstruction: {scan: {look_around_period_s: 0.0}}}'
  stderr_has: reconstruction.scan.look_around_period_s
- id: range.reconstruction.scan.pitch_amplitude_deg
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {scan: {pitch_amplitude_deg: -1.0}}}'
  stderr_has: reconstruction.scan.pitch_amplitude_deg
- id: range.reconstruction.scan.pitch_mean_deg
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{reconstruction: {scan: {pitch_mean_deg: -91.0}}}'
  stderr_has: reconstruction.scan.pitch_mean_deg
- id: range.reconstruction.scan.room_pan_s
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{reconstruction: {scan: {room_pan_s: -1.0}}}'
  stderr_has: reconstruction.scan.room_pan_s
- id: range.reconstruction.scan.pan_radius_m
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{reconstruction: {scan: {pan_radius_m: -1.0}}}'
  stderr_has: reconstruction.scan.pan_radius_m
- id: range.reconstruction.scan.lidar_every_s
  category: range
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
  - '{reconstruction: {scan: {lidar_every_s: 0.0}}}'
  stderr_has: reconstruction.scan.lidar_every_s
- id: range.reconstruction.scan.lidar_width
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {scan: {lidar_width: 7}}}'
  stderr_has: reconstruction.scan.lidar_width
- id: range.reconstruction.scan.lidar_height
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {scan: {lidar_height: 7}}}'
  stderr_has: reconstruction.scan.lidar_height
- id: range.reconstruction.odometry.scale_error
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{reconstruction: {odometry: {scale_error: -1.75}}}'
  stderr_has: reconstruction.odometry.scale_error
- id: range.reconstruction.sfm.frame_stride
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{reconstruction: {sfm: {frame_stride: 0}}}'
  stderr_has: reconstruction.sfm.frame_stride
- id: range.reconstruction.sfm.max_num_features
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {sfm: {max_num_features: 63}}}'
  stderr_has: reconstruction.sfm.max_num_features
- id: range.reconstruction.sfm.first_octave
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{reconstruction: {sfm: {first_octave: -2}}}'
  stderr_has: reconstruction.sfm.first_octave
- id: range.reconstruction.sfm.peak_threshold
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{reconstruction: {sfm: {peak_threshold: 0.0}}}'
  stderr_has: reconstruction.sfm.peak_threshold
- id: range.reconstruction.sfm.sequential_overlap
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{reconstruction: {sfm: {sequential_overlap: 0}}}'
  stderr_has: reconstruction.sfm.sequential_overlap
- id: range.reconstruction.sfm.abs_pose_min_num_inliers
  category: range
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
  - '{reconstruction: {sfm: {abs_pose_min_num_inliers: 2}}}'
  stderr_has: reconstruction.sfm.abs_pose_min_num_inliers
- id: range.reconstruction.sfm.init_min_num_inliers
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {sfm: {init_min_num_inliers: 2}}}'
  stderr_has: reconstruction.sfm.init_min_num_inliers
- id: range.reconstruction.sfm.leftover_min_inliers
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {sfm: {leftover_min_inliers: 2}}}'
  stderr_has: reconstruction.sfm.leftover_min_inliers
- id: range.reconstruction.sfm.leftover_max_scale_ratio
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{reconstruction: {sfm: {leftover_max_scale_ratio: -0.5}}}'
  stderr_has: reconstruction.sfm.leftover_max_scale_ratio
- id: range.reconstruction.sfm.max_scale_disagreement
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{reconstruction: {sfm: {max_scale_disagreement: -0.5}}}'
  stderr_has: reconstruction.sfm.max_scale_disagreement
- id: range.reconstruction.sfm.ba_local_max_iterations
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {sfm: {ba_local_max_iterations: 0}}}'
  stderr_has: reconstruction.sfm.ba_local_max_iterations
- id: range.reconstruction.sfm.ba_global_max_iterations
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{reconstruction: {sfm: {ba_global_max_iterations: 0}}}'
  stderr_has: reconstruction.sfm.ba_global_max_iterations
- id: range.reconstruction.sfm.ba_global_frames_ratio
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{reconstruction: {sfm: {ba_global_frames_ratio: 1.0}}}'
  stderr_has: reconstruction.sfm.ba_global_frames_ratio
- id: range.reconstruction.sfm.num_threads
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{reconstruction: {sfm: {num_threads: 0}}}'
  stderr_has: reconstruction.sfm.num_threads
- id: range.reconstruction.sfm.leftover_depth_scale_frames
  category: range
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
  - '{reconstruction: {sfm: {leftover_depth_scale_frames: 0}}}'
  stderr_has: reconstruction.sfm.leftover_depth_scale_frames
- id: range.reconstruction.scan_matching.pixel_stride
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {scan_matching: {pixel_stride: 0}}}'
  stderr_has: reconstruction.scan_matching.pixel_stride
- id: range.reconstruction.scan_matching.every_s
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {scan_matching: {every_s: 0.0}}}'
  stderr_has: reconstruction.scan_matching.every_s
- id: range.reconstruction.scan_matching.max_depth_m
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{reconstruction: {scan_matching: {max_depth_m: 0.0}}}'
  stderr_has: reconstruction.scan_matching.max_depth_m
- id: range.reconstruction.scan_matching.voxel_m
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{reconstruction: {scan_matching: {voxel_m: 0.0}}}'
  stderr_has: reconstruction.scan_matching.voxel_m
- id: range.reconstruction.scan_matching.loop_scan_stride
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {scan_matching: {loop_scan_stride: 0}}}'
  stderr_has: reconstruction.scan_matching.loop_scan_stride
- id: range.reconstruction.scan_matching.rotation_sigma_deg
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{reconstruction: {scan_matching: {rotation_sigma_deg: 0.0}}}'
  stderr_has: reconstruction.scan_matching.rotation_sigma_deg
- id: range.reconstruction.scan_matching.translation_sigma_m
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{reconstruction: {scan_matching: {translation_sigma_m: 0.0}}}'
  stderr_has: reconstruction.scan_matching.translation_sigma_m
- id: range.reconstruction.scan_matching.max_rmse_m
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{reconstruction: {scan_matching: {max_rmse_m: 0.0}}}'
  stderr_has: reconstruction.scan_matching.max_rmse_m
- id: range.reconstruction.pose_graph.sfm_rotation_sigma_deg
  category: range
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
  - '{reconstruction: {pose_graph: {sfm_rotation_sigma_deg: 0.0}}}'
  stderr_has: reconstruction.pose_graph.sfm_rotation_sigma_deg
- id: range.reconstruction.pose_graph.sfm_translation_sigma_m
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {pose_graph: {sfm_translation_sigma_m: 0.0}}}'
  stderr_has: reconstruction.pose_graph.sfm_translation_sigma_m
- id: range.reconstruction.pose_graph.sfm_edge_levels
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {pose_graph: {sfm_edge_levels: 0}}}'
  stderr_has: reconstruction.pose_graph.sfm_edge_levels
- id: range.reconstruction.pose_graph.robust_threshold
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{reconstruction: {pose_graph: {robust_threshold: 0.0}}}'
  stderr_has: reconstruction.pose_graph.robust_threshold
- id: range.reconstruction.pose_graph.odometry_sigma_scale
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{reconstruction: {pose_graph: {odometry_sigma_scale: 0.0}}}'
  stderr_has: reconstruction.pose_graph.odometry_sigma_scale
- id: range.reconstruction.map.voxel_size_m
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {map: {voxel_size_m: -0.99}}}'
  stderr_has: reconstruction.map.voxel_size_m
- id: range.reconstruction.map.frame_stride
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{reconstruction: {map: {frame_stride: 0}}}'
  stderr_has: reconstruction.map.frame_stride
- id: range.reconstruction.map.pixel_stride
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{reconstruction: {map: {pixel_stride: 0}}}'
  stderr_has: reconstruction.map.pixel_stride
- id: range.reconstruction.map.max_depth_m
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{reconstruction: {map: {max_depth_m: 0.0}}}'
  stderr_has: reconstruction.map.max_depth_m
- id: range.reconstruction.map.min_free_observations
  category: range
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
  - '{reconstruction: {map: {min_free_observations: 0}}}'
  stderr_has: reconstruction.map.min_free_observations
- id: range.reconstruction.map.min_surface_hits
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{reconstruction: {map: {min_surface_hits: 0}}}'
  stderr_has: reconstruction.map.min_surface_hits
- id: range.reconstruction.map.tsdf_voxel_m
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {map: {tsdf_voxel_m: -0.9975}}}'
  stderr_has: reconstruction.map.tsdf_voxel_m
- id: range.reconstruction.map.tsdf_truncation_m
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{reconstruction: {map: {tsdf_truncation_m: 0.0}}}'
  stderr_has: reconstruction.map.tsdf_truncation_m
- id: range.reconstruction.map.tsdf_frame_stride
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{reconstruction: {map: {tsdf_frame_stride: 0}}}'
  stderr_has: reconstruction.map.tsdf_frame_stride
- id: range.reconstruction.min_frames
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {min_frames: 1}}'
  stderr_has: reconstruction.min_frames
- id: range.perception.top_k
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{perception: {top_k: 0}}'
  stderr_has: perception.top_k
- id: range.perception.batch_size
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{perception: {batch_size: 0}}'
  stderr_has: perception.batch_size
- id: range.perception.num_threads
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{perception: {num_threads: -1}}'
  stderr_has: perception.num_threads
- id: range.director.num_waypoints
  category: range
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
  - '{director: {num_waypoints: -1}}'
  stderr_has: director.num_waypoints
- id: range.director.max_waypoints
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{director: {max_waypoints: 0}}'
  stderr_has: director.max_waypoints
- id: range.director.min_room_frames
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{director: {min_room_frames: 0}}'
  stderr_has: director.min_room_frames
- id: range.director.chat_timeout_s
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{director: {chat_timeout_s: 0.0}}'
  stderr_has: director.chat_timeout_s
- id: range.director.chat_max_retries
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{director: {chat_max_retries: -1}}'
  stderr_has: director.chat_max_retries
- id: range.refinement.iterations
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{refinement: {iterations: 0}}'
  stderr_has: refinement.iterations
- id: range.refinement.stop_after_unchanged
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{refinement: {stop_after_unchanged: -1}}'
  stderr_has: refinement.stop_after_unchanged
- id: range.refinement.local.every
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {local: {every: -1}}}'
  stderr_has: refinement.local.every
- id: range.refinement.local.candidates
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{refinement: {local: {candidates: 0}}}'
  stderr_has: refinement.local.candidates
- id: range.refinement.local.radius_m
  category: range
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
  - '{refinement: {local: {radius_m: 0.0}}}'
  stderr_has: refinement.local.radius_m
- id: range.refinement.local.min_radius_m
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {local: {min_radius_m: 0.0}}}'
  stderr_has: refinement.local.min_radius_m
- id: range.refinement.local.max_radius_m
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {local: {max_radius_m: 0.0}}}'
  stderr_has: refinement.local.max_radius_m
- id: range.refinement.local.rot_deg
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{refinement: {local: {rot_deg: 0.0}}}'
  stderr_has: refinement.local.rot_deg
- id: range.refinement.local.min_rot_deg
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{refinement: {local: {min_rot_deg: 0.0}}}'
  stderr_has: refinement.local.min_rot_deg
- id: range.refinement.local.max_rot_deg
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{refinement: {local: {max_rot_deg: 0.0}}}'
  stderr_has: refinement.local.max_rot_deg
- id: range.refinement.local.wins_to_grow
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{refinement: {local: {wins_to_grow: 0}}}'
  stderr_has: refinement.local.wins_to_grow
- id: range.refinement.local.losses_to_shrink
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {local: {losses_to_shrink: 0}}}'
  stderr_has: refinement.local.losses_to_shrink
- id: range.refinement.candidates
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{refinement: {candidates: 0}}'
  stderr_has: refinement.candidates
- id: range.refinement.trust_radius_m
  category: range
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
  - '{refinement: {trust_radius_m: 0.0}}'
  stderr_has: refinement.trust_radius_m
- id: range.refinement.trust_rot_deg
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {trust_rot_deg: 0.0}}'
  stderr_has: refinement.trust_rot_deg
- id: range.refinement.trust_shrink_per_win
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {trust_shrink_per_win: 0.0}}'
  stderr_has: refinement.trust_shrink_per_win
- id: range.refinement.trust_radius_min_m
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{refinement: {trust_radius_min_m: 0.0}}'
  stderr_has: refinement.trust_radius_min_m
- id: range.refinement.trust_rot_min_deg
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{refinement: {trust_rot_min_deg: 0.0}}'
  stderr_has: refinement.trust_rot_min_deg
- id: range.refinement.z_min_m
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{refinement: {z_min_m: -1.0}}'
  stderr_has: refinement.z_min_m
- id: range.refinement.z_max_m
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{refinement: {z_max_m: -1.0}}'
  stderr_has: refinement.z_max_m
- id: range.refinement.safety_margin_m
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {safety_margin_m: -1.0}}'
  stderr_has: refinement.safety_margin_m
- id: range.refinement.max_resample_rounds
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{refinement: {max_resample_rounds: 0}}'
  stderr_has: refinement.max_resample_rounds
- id: range.refinement.max_offset_m
  category: range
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
  - '{refinement: {max_offset_m: -1.0}}'
  stderr_has: refinement.max_offset_m
- id: range.refinement.trust_tilt_deg
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {trust_tilt_deg: -1.0}}'
  stderr_has: refinement.trust_tilt_deg
- id: range.refinement.kernel.trans_lengthscale_m
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {kernel: {trans_lengthscale_m: 0.0}}}'
  stderr_has: refinement.kernel.trans_lengthscale_m
- id: range.refinement.kernel.rot_lengthscale_rad
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{refinement: {kernel: {rot_lengthscale_rad: 0.0}}}'
  stderr_has: refinement.kernel.rot_lengthscale_rad
- id: range.refinement.kernel.outputscale
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{refinement: {kernel: {outputscale: 0.0}}}'
  stderr_has: refinement.kernel.outputscale
- id: range.refinement.kernel.eps
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{refinement: {kernel: {eps: 0.0}}}'
  stderr_has: refinement.kernel.eps
- id: range.refinement.evidence_fit.trans_lengthscale_bounds_m.length
  category: list_length
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{refinement: {evidence_fit: {trans_lengthscale_bounds_m: [1.0, 1.0, 1.0]}}}'
  stderr_has: refinement.evidence_fit.trans_lengthscale_bounds_m
- id: range.refinement.evidence_fit.rot_lengthscale_bounds_rad.length
  category: list_length
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {evidence_fit: {rot_lengthscale_bounds_rad: [1.0, 1.0, 1.0]}}}'
  stderr_has: refinement.evidence_fit.rot_lengthscale_bounds_rad
- id: range.refinement.evidence_fit.outputscale_bounds.length
  category: list_length
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{refinement: {evidence_fit: {outputscale_bounds: [1.0, 1.0, 1.0]}}}'
  stderr_has: refinement.evidence_fit.outputscale_bounds
- id: range.refinement.evidence_fit.max_iterations
  category: range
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
  - '{refinement: {evidence_fit: {max_iterations: 0}}}'
  stderr_has: refinement.evidence_fit.max_iterations
- id: range.refinement.oracle.center_crop_fraction
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {oracle: {center_crop_fraction: 0.0}}}'
  stderr_has: refinement.oracle.center_crop_fraction
- id: range.refinement.oracle.eye_level_min_m
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {oracle: {eye_level_min_m: -1.0}}}'
  stderr_has: refinement.oracle.eye_level_min_m
- id: range.refinement.oracle.eye_level_max_m
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{refinement: {oracle: {eye_level_max_m: -1.0}}}'
  stderr_has: refinement.oracle.eye_level_max_m
- id: range.refinement.oracle.vlm_timeout_s
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{refinement: {oracle: {vlm_timeout_s: 0.0}}}'
  stderr_has: refinement.oracle.vlm_timeout_s
- id: range.refinement.oracle.vlm_max_retries
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{refinement: {oracle: {vlm_max_retries: -1}}}'
  stderr_has: refinement.oracle.vlm_max_retries
- id: range.refinement.oracle.noise_seed
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{refinement: {oracle: {noise_seed: -1}}}'
  stderr_has: refinement.oracle.noise_seed
- id: range.refinement.render_width
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{refinement: {render_width: -1}}'
  stderr_has: refinement.render_width
- id: range.refinement.render_height
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{refinement: {render_height: -1}}'
  stderr_has: refinement.render_height
- id: range.refinement.render_supersample
  category: range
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
  - '{refinement: {render_supersample: 0}}'
  stderr_has: refinement.render_supersample
- id: range.refinement.seed
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {seed: -1}}'
  stderr_has: refinement.seed
- id: range.planning.safety_margin_m
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{planning: {safety_margin_m: -1.0}}'
  stderr_has: planning.safety_margin_m
- id: range.planning.clearance_scale_m
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{planning: {clearance_scale_m: 0.0}}'
  stderr_has: planning.clearance_scale_m
- id: range.planning.max_box_half_width_m
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{planning: {max_box_half_width_m: -0.975}}'
  stderr_has: planning.max_box_half_width_m
- id: range.planning.box_end_extension_m
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{planning: {box_end_extension_m: -1.0}}'
  stderr_has: planning.box_end_extension_m
- id: range.planning.pieces_per_box
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{planning: {pieces_per_box: 0}}'
  stderr_has: planning.pieces_per_box
- id: range.planning.waypoint_nudge_m
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{planning: {waypoint_nudge_m: -1.0}}'
  stderr_has: planning.waypoint_nudge_m
- id: range.planning.default_waypoint_tolerance_m
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{planning: {default_waypoint_tolerance_m: -1.0}}'
  stderr_has: planning.default_waypoint_tolerance_m
- id: range.planning.limits.speed_max_mps
  category: range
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
  - '{planning: {limits: {speed_max_mps: 1e-6}}}'
  stderr_has: planning.limits.speed_max_mps
- id: range.planning.limits.acc_max_mps2
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{planning: {limits: {acc_max_mps2: 1e-6}}}'
  stderr_has: planning.limits.acc_max_mps2
- id: range.planning.limits.yaw_rate_max_deg_s
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{planning: {limits: {yaw_rate_max_deg_s: 1e-6}}}'
  stderr_has: planning.limits.yaw_rate_max_deg_s
- id: range.planning.limits.tilt_max_deg
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{planning: {limits: {tilt_max_deg: 1e-6}}}'
  stderr_has: planning.limits.tilt_max_deg
- id: range.planning.solver.samples_per_piece
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{planning: {solver: {samples_per_piece: 0}}}'
  stderr_has: planning.solver.samples_per_piece
- id: range.planning.solver.constraint_margin
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{planning: {solver: {constraint_margin: -1.0}}}'
  stderr_has: planning.solver.constraint_margin
- id: range.planning.solver.max_iterations
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{planning: {solver: {max_iterations: 0}}}'
  stderr_has: planning.solver.max_iterations
- id: range.planning.solver.nlp_rounds
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{planning: {solver: {nlp_rounds: 0}}}'
  stderr_has: planning.solver.nlp_rounds
- id: range.planning.solver.tolerance
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{planning: {solver: {tolerance: 0.0}}}'
  stderr_has: planning.solver.tolerance
- id: range.planning.solver.constraint_tolerance
  category: range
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
  - '{planning: {solver: {constraint_tolerance: 0.0}}}'
  stderr_has: planning.solver.constraint_tolerance
- id: range.planning.solver.lbfgs_history
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{planning: {solver: {lbfgs_history: 0}}}'
  stderr_has: planning.solver.lbfgs_history
- id: range.planning.solver.min_piece_s
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{planning: {solver: {min_piece_s: 0.0}}}'
  stderr_has: planning.solver.min_piece_s
- id: range.planning.solver.max_piece_s
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{planning: {solver: {max_piece_s: 0.0}}}'
  stderr_has: planning.solver.max_piece_s
- id: range.planning.solver.warm_start_speed_mps
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{planning: {solver: {warm_start_speed_mps: -0.95}}}'
  stderr_has: planning.solver.warm_start_speed_mps
- id: range.planning.solver.retries
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{planning: {solver: {retries: -1}}}'
  stderr_has: planning.solver.retries
- id: range.planning.solver.check_rate_hz
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{planning: {solver: {check_rate_hz: 4.0}}}'
  stderr_has: planning.solver.check_rate_hz
- id: range.control.control_period_s
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{control: {control_period_s: -0.9995}}'
  stderr_has: control.control_period_s
- id: range.control.horizon_steps
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{control: {horizon_steps: 1}}'
  stderr_has: control.horizon_steps
- id: range.control.horizon_step_s
  category: range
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
  - '{control: {horizon_step_s: 0.0}}'
  stderr_has: control.horizon_step_s
- id: range.control.integration_substeps
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{control: {integration_substeps: 0}}'
  stderr_has: control.integration_substeps
- id: range.control.progress_speed_max
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{control: {progress_speed_max: 0.0}}'
  stderr_has: control.progress_speed_max
- id: range.control.thrust_slew_n_per_s
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{control: {thrust_slew_n_per_s: 0.0}}'
  stderr_has: control.thrust_slew_n_per_s
- id: range.control.latency_compensation_s
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{control: {latency_compensation_s: -1.0}}'
  stderr_has: control.latency_compensation_s
- id: range.control.osqp_eps
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{control: {osqp_eps: 0.0}}'
  stderr_has: control.osqp_eps
- id: range.control.osqp_max_iter
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{control: {osqp_max_iter: 0}}'
  stderr_has: control.osqp_max_iter
- id: range.control.ipopt_max_iter
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{control: {ipopt_max_iter: 0}}'
  stderr_has: control.ipopt_max_iter
- id: range.control.ipopt_tol
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{control: {ipopt_tol: 0.0}}'
  stderr_has: control.ipopt_tol
- id: range.control.ipopt_accept_defect
  category: range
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
  - '{control: {ipopt_accept_defect: 0.0}}'
  stderr_has: control.ipopt_accept_defect
- id: range.control.ipopt_lbfgs_history
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{control: {ipopt_lbfgs_history: 0}}'
  stderr_has: control.ipopt_lbfgs_history
- id: range.control.max_consecutive_solver_failures
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{control: {max_consecutive_solver_failures: 0}}'
  stderr_has: control.max_consecutive_solver_failures
- id: range.control.land_speed_m_s
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{control: {land_speed_m_s: 0.0}}'
  stderr_has: control.land_speed_m_s
- id: range.control.floor_z_m
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{control: {floor_z_m: -16.0}}'
  stderr_has: control.floor_z_m
- id: range.control.feasibility_thrust_fraction
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{control: {feasibility_thrust_fraction: 0.0}}'
  stderr_has: control.feasibility_thrust_fraction
- id: range.execution.hardware.mass_scale
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{execution: {hardware: {mass_scale: 0.0}}}'
  stderr_has: execution.hardware.mass_scale
- id: range.execution.hardware.inertia_scale.length
  category: list_length
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{execution: {hardware: {inertia_scale: [1.0, 1.0, 1.0, 1.0]}}}'
  stderr_has: execution.hardware.inertia_scale
- id: range.execution.hardware.motor_time_constant_scale
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{execution: {hardware: {motor_time_constant_scale: 0.0}}}'
  stderr_has: execution.hardware.motor_time_constant_scale
- id: range.execution.hardware.thrust_map_gain.length
  category: list_length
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
  - '{execution: {hardware: {thrust_map_gain: [1.0, 1.0, 1.0, 1.0, 1.0]}}}'
  stderr_has: execution.hardware.thrust_map_gain
- id: range.execution.hardware.drag_scale
  category: range
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{execution: {hardware: {drag_scale: -1.0}}}'
  stderr_has: execution.hardware.drag_scale
- id: range.execution.hardware.latency_s
  category: range
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{execution: {hardware: {latency_s: -1.0}}}'
  stderr_has: execution.hardware.latency_s
- id: range.execution.hardware.gust_peak_speed_m_s
  category: range
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{execution: {hardware: {gust_peak_speed_m_s: -1.0}}}'
  stderr_has: execution.hardware.gust_peak_speed_m_s
- id: range.execution.hardware.gust_duration_s
  category: range
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{execution: {hardware: {gust_duration_s: 0.0}}}'
  stderr_has: execution.hardware.gust_duration_s
- id: range.execution.hardware.gusts_per_10_s
  category: range
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{execution: {hardware: {gusts_per_10_s: -1.0}}}'
  stderr_has: execution.hardware.gusts_per_10_s
- id: range.execution.hardware.seed
  category: range
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{execution: {hardware: {seed: -1}}}'
  stderr_has: execution.hardware.seed
- id: range.execution.footage_fps
  category: range
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{execution: {footage_fps: -0.5}}'
  stderr_has: execution.footage_fps
- id: range.execution.camera_pitch_deg
  category: range
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{execution: {camera_pitch_deg: -136.0}}'
  stderr_has: execution.camera_pitch_deg
- id: range.execution.settle_s
  category: range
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
  - '{execution: {settle_s: -1.0}}'
  stderr_has: execution.settle_s
