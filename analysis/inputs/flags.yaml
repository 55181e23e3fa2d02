# Written by build_corpus.py; see its docstring.
- id: render.pose.0
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 1,2,3
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose.1
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - a,b,c,d
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose.2
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 1,2,3,4,5
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose.3
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - nan,1,1.5,0
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose.4
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 1,inf,1.5,0
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose.5
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - ''
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose.6
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 1e400,1,1,0
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose.7
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 1;2;3;4
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose.8
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 5000,1,1.5,0
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pitch_nan
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2,2,1.5,0
  - --pitch_deg
  - nan
  - --out
  - '{dir}/v.png'
  stderr_has: --pitch_deg
- id: render.pitch_huge
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2,2,1.5,0
  - --pitch_deg
  - '400'
  - --out
  - '{dir}/v.png'
  stderr_has: --pitch_deg
- id: render.out_suffix
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2,2,1.5,0
  - --out
  - '{dir}/v.bmp'
  stderr_has: --out
- id: render.out_under_file
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2,2,1.5,0
  - --out
  - '{dir}/afile/v.png'
  stderr_has: --out
  files:
    afile: 'x

      '
- id: render.out_is_dir
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2,2,1.5,0
  - --out
  - '{dir}/d.png'
  stderr_has: --out
  files:
    d.png/keep: 'x

      '
- id: render.kind_bad
  category: flag
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2,2,1.5,0
  - --kind
  - normal
  - --out
  - '{dir}/v.png'
- id: render.pose_in_wall
  category: scene_check
  expect_exit: 2
  argv:
  - render
  - --pose
  - 0.0,2.0,1.5,0
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose_outside
  category: scene_check
  expect_exit: 2
  argv:
  - render
  - --pose
  - -20,-20,1.5,0
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: render.pose_underground
  category: scene_check
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2,2,-3,0
  - --out
  - '{dir}/v.png'
  stderr_has: --pose
- id: show.port_huge
  category: flag
  expect_exit: 2
  argv:
  - show
  - --port
  - '99999'
  - --seconds
  - '0'
  stderr_has: --port
- id: show.port_zero
  category: flag
  expect_exit: 2
  argv:
  - show
  - --port
  - '0'
  - --seconds
  - '0'
  stderr_has: --port
- id: show.port_negative
  category: flag
  expect_exit: 2
  argv:
  - show
  - --port
  - '-5'
  - --seconds
  - '0'
  stderr_has: --port
- id: show.port_text
  category: flag
  expect_exit: 2
  argv:
  - show
  - --port
  - http
  - --seconds
  - '0'
- id: show.seconds_negative
  category: flag
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '-3'
  stderr_has: --seconds
- id: show.seconds_nan
  category: flag
  expect_exit: 2
  argv:
  - show
  - --seconds
  - nan
  stderr_has: --seconds
- id: show.html_under_file
  category: flag
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --html
  - '{dir}/afile/s.html'
  stderr_has: --html
  files:
    afile: 'x

      '
- id: show.html_suffix
  category: flag
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --html
  - '{dir}/s.png'
  stderr_has: --html
- id: refine.name_slash
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --name
  - a/b
  stderr_has: --name
- id: refine.name_dotdot
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --name
  - ../../etc
  stderr_has: --name
- id: refine.name_empty
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --name
  - ''
  stderr_has: --name
- id: refine.iterations_zero
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --iterations
  - '0'
  stderr_has: --iterations
- id: refine.iterations_negative
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --iterations
  - '-4'
  stderr_has: --iterations
- id: refine.iterations_huge
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --iterations
  - '100000000'
  stderr_has: --iterations
- id: refine.target_missing
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2,2,1.5,0
  - --oracle
  - reference_view
  stderr_has: --target_pose
- id: refine.target_bad
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2,2,1.5,0
  - --oracle
  - reference_view
  - --target_pose
  - 1,2
  stderr_has: --target_pose
- id: refine.target_nan
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2,2,1.5,0
  - --oracle
  - reference_view
  - --target_pose
  - 1,2,nan,0
  stderr_has: --target_pose
- id: refine.target_in_wall
  category: scene_check
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2,2,1.5,0
  - --oracle
  - reference_view
  - --target_pose
  - 0.0,2.0,1.5,0
  stderr_has: --target_pose
- id: refine.pose_in_wall
  category: scene_check
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 0.0,2.0,1.5,0
  - --description
  - the sofa
  stderr_has: --pose
- id: refine.description_missing
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2,2,1.5,0
  stderr_has: --description
- id: refine.description_long
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2,2,1.5,0
  - --description
  - 'sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa
    sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa sofa '
  stderr_has: --description
- id: refine.oracle_bad
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2,2,1.5,0
  - --oracle
  - human
- id: refine.six_dof
  category: flag
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2,2,1.5,0
  - --description
  - sofa
  - --scenario_text
  - '{refinement: {six_dof: true}}'
  stderr_has: six_dof
- id: plan_tour.auto_zero
  category: flag
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '0'
  - --out_dir
  - '{dir}/o'
  stderr_has: --auto
- id: plan_tour.auto_one
  category: flag
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '1'
  - --out_dir
  - '{dir}/o'
  stderr_has: --auto
- id: plan_tour.auto_huge
  category: flag
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '500'
  - --out_dir
  - '{dir}/o'
  stderr_has: --auto
- id: plan_tour.auto_negative
  category: flag
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '-3'
  - --out_dir
  - '{dir}/o'
  stderr_has: --auto
- id: plan_tour.auto_text
  category: flag
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - eight
  - --out_dir
  - '{dir}/o'
- id: plan_tour.out_under_file
  category: flag
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/afile/o'
  stderr_has: --out_dir
  files:
    afile: 'x

      '
- id: plan_tour.waypoints.0
  category: flag
  expect_exit: 2
  argv: &id001
  - plan-tour
  - --waypoints
  - '{dir}/w.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: malformed
  files:
    w.yaml: '- {position: [1, 2}

      '
- id: plan_tour.waypoints.1
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: UTF-8
  files:
    w.yaml: hex:ff00fe00000000
- id: plan_tour.waypoints.2
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: list
  files:
    w.yaml: ''
- id: plan_tour.waypoints.3
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: entry 0
  files:
    w.yaml: '- {position: [1, 2], yaw_deg: 0}

      - {position: [3, 2, 1.5]}

      '
- id: plan_tour.waypoints.4
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: tolerance_m
  files:
    w.yaml: '- {position: [1.5, 1.5, 1.5], tolerance_m: wide}

      - {position: [3.5, 2.5, 1.5]}

      '
- id: plan_tour.waypoints.5
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: tolerance_m
  files:
    w.yaml: '- {position: [1.5, 1.5, 1.5], tolerance_m: -0.2}

      - {position: [3.5, 2.5, 1.5]}

      '
- id: plan_tour.waypoints.6
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: finite
  files:
    w.yaml: '- {position: [1.5, .nan, 1.5]}

      - {position: [3.5, 2.5, 1.5]}

      '
- id: plan_tour.waypoints.7
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: yaw_deg
  files:
    w.yaml: '- {position: [1.5, 1.5, 1.5], yaw_deg: .inf}

      - {position: [3.5, 2.5, 1.5]}

      '
- id: plan_tour.waypoints.8
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: unknown key
  files:
    w.yaml: '- {position: [1.5, 1.5, 1.5], yaw: 90}

      - {position: [3.5, 2.5, 1.5]}

      '
- id: plan_tour.waypoints.9
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: mapping
  files:
    w.yaml: '- [1.5, 1.5, 1.5]

      - [3.5, 2.5, 1.5]

      '
- id: plan_tour.waypoints.10
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: 2 waypoints
  files:
    w.yaml: '- {position: [1.5, 1.5, 1.5]}

      '
- id: plan_tour.waypoints.11
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: waypoint
  files:
    w.yaml: '- {position: [0.0, 2.0, 1.5]}

      - {position: [3.5, 2.5, 1.5]}

      '
- id: plan_tour.waypoints.12
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: duplicate
  files:
    w.yaml: '- {position: [1.5, 1.5, 1.5], position: [2, 2, 2]}

      - {position: [3.5, 2.5, 1.5]}

      '
- id: plan_tour.waypoints.13
  category: flag
  expect_exit: 2
  argv: *id001
  stderr_has: number
  files:
    w.yaml: '- {position: [true, 1.5, 1.5]}

      - {position: [3.5, 2.5, 1.5]}

      '
- id: plan_tour.waypoints_missing
  category: flag
  expect_exit: 2
  argv:
  - plan-tour
  - --waypoints
  - '{dir}/none.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: --waypoints
- id: plan_race.solver_bad
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --solver
  - cplex
  - --out_dir
  - '{dir}/o'
  stderr_has: --solver
- id: plan_race.track_missing
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --track
  - '{dir}/t.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: --track
- id: plan_race.track_malformed
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --track
  - '{dir}/t.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: --track
  files:
    t.yaml: 'initState: {pos: [1, 2

      '
- id: plan_race.track_not_utf8
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --track
  - '{dir}/t.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: UTF-8
  files:
    t.yaml: hex:6f72646572733a205b2747e931275d0a
- id: plan_race.track_fields_missing
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --track
  - '{dir}/t.yaml'
  - --out_dir
  - '{dir}/o'
  files:
    t.yaml: 'orders: [G1]

      '
- id: plan_race.track_gate_not_mapping
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --track
  - '{dir}/t.yaml'
  - --out_dir
  - '{dir}/o'
  files:
    t.yaml: 'initState: {pos: [0, 0, 1]}

      endState: {pos: [5, 0, 1]}

      orders: [G1]

      G1: 5

      '
- id: plan_race.track_gate_nan
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --track
  - '{dir}/t.yaml'
  - --out_dir
  - '{dir}/o'
  files:
    t.yaml: 'initState: {pos: [0, 0, 1]}

      endState: {pos: [5, 0, 1]}

      orders: [G1]

      G1: {type: SingleBall, position: [.nan, 0, 1], radius: 1.0}

      '
- id: plan_race.track_start_nan
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --track
  - '{dir}/t.yaml'
  - --out_dir
  - '{dir}/o'
  files:
    t.yaml: 'initState: {pos: [.inf, 0, 1]}

      endState: {pos: [5, 0, 1]}

      orders: [G1]

      G1: {type: SingleBall, position: [2, 0, 1], radius: 1.0}

      '
- id: plan_race.quad_malformed
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --quad
  - '{dir}/q.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: --quad
  files:
    q.yaml: 'mass: [1

      '
- id: plan_race.quad_nan_mass
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --quad
  - '{dir}/q.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: --quad
  files:
    q.yaml: 'mass: .nan

      inertia: [0.003, 0.003, 0.005]

      armLength: 0.15

      torCoeff: 0.01

      thrust_max: 8.5

      omega_max: [10, 10, 3]

      '
- id: plan_race.quad_weak
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --quad
  - '{dir}/q.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: --quad
  files:
    q.yaml: 'mass: 0.85

      inertia: [0.003, 0.003, 0.005]

      armLength: 0.15

      torCoeff: 0.01

      thrust_max: 2.1

      omega_max: [10, 10, 3]

      '
- id: plan_race.quad_no_turn
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --quad
  - '{dir}/q.yaml'
  - --out_dir
  - '{dir}/o'
  stderr_has: --quad
  files:
    q.yaml: 'mass: 0.85

      inertia: [0.003, 0.003, 0.005]

      armLength: 0.15

      torCoeff: 0.01

      thrust_max: 8.5

      omega_max: [0.001, 0.001, 0.001]

      '
- id: plan_race.quad_missing_field
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --quad
  - '{dir}/q.yaml'
  - --out_dir
  - '{dir}/o'
  files:
    q.yaml: 'mass: 0.85

      '
- id: plan_race.out_under_file
  category: flag
  expect_exit: 2
  argv:
  - plan-race
  - --track
  - '{shared}/benchmarks/togt/race_uzh_7g_multiprisma.yaml'
  - --quad
  - '{shared}/benchmarks/togt/cpc_quad.yaml'
  - --out_dir
  - '{dir}/afile/o'
  stderr_has: --out_dir
  files:
    afile: 'x

      '
- id: fly.trajectory_bad
  category: flag
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - loop_the_loop
- id: fly.vehicle_missing
  category: flag
  expect_exit: 2
  argv:
  - fly
  - --vehicle
  - nope
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/f'
  stderr_has: vehicle
- id: fly.out_under_file
  category: flag
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/afile/f'
  stderr_has: --out_dir
  files:
    afile: 'x

      '
- id: reconstruct.focal_zero
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --focal_px
  - '0'
  - --out_dir
  - '{dir}/r'
  stderr_has: --focal_px
- id: reconstruct.focal_nan
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --focal_px
  - nan
  - --out_dir
  - '{dir}/r'
  stderr_has: --focal_px
- id: reconstruct.rate_negative
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --rate_hz
  - '-30'
  - --out_dir
  - '{dir}/r'
  stderr_has: --rate_hz
- id: reconstruct.images_no_trajectory
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --images
  - '{dir}'
  - --out_dir
  - '{dir}/r'
  stderr_has: --trajectory
- id: reconstruct.images_missing
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --images
  - '{dir}/none'
  - --trajectory
  - '{dir}/t.log'
  - --out_dir
  - '{dir}/r'
  stderr_has: --images
  files:
    t.log: 'x

      '
- id: reconstruct.trajectory_not_utf8
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --images
  - '{dir}/img'
  - --trajectory
  - '{dir}/t.log'
  - --out_dir
  - '{dir}/r'
  stderr_has: UTF-8
  files:
    t.log: hex:fffe0041
    img/keep.txt: 'x

      '
- id: reconstruct.trajectory_malformed
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --images
  - '{dir}/img'
  - --trajectory
  - '{dir}/t.log'
  - --out_dir
  - '{dir}/r'
  stderr_has: trajectory
  files:
    t.log: '0 0 1

      1 0 0

      '
    img/keep.txt: 'x

      '
- id: reconstruct.trajectory_nan
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --images
  - '{dir}/img'
  - --trajectory
  - '{dir}/t.log'
  - --out_dir
  - '{dir}/r'
  stderr_has: trajectory
  files:
    t.log: '0 0 1

      nan 0 0 0

      0 1 0 0

      0 0 1 0

      0 0 0 1

      '
    img/keep.txt: 'x

      '
- id: reconstruct.out_under_file
  category: flag
  expect_exit: 2
  argv:
  - reconstruct
  - --out_dir
  - '{dir}/afile/r'
  stderr_has: --out_dir
  files:
    afile: 'x

      '
- id: scan.render_source_bad
  category: flag
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{reconstruction: {render_source: photogrammetry}}'
  stderr_has: render_source
- id: train_encoder.config_text.0
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{epochs: -1}'
  stderr_has: epochs
- id: train_encoder.config_text.1
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{epochs: 0}'
  stderr_has: epochs
- id: train_encoder.config_text.2
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{learning_rate: .nan}'
  stderr_has: learning_rate
- id: train_encoder.config_text.3
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{learning_rate: 1e-3, epochs: many}'
  stderr_has: epochs
- id: train_encoder.config_text.4
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{scene_seeds: [1000]}'
  stderr_has: held-out
- id: train_encoder.config_text.5
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{scene_kinds: [castle]}'
  stderr_has: scene_kinds
- id: train_encoder.config_text.6
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{scene_kinds: []}'
  stderr_has: scene_kinds
- id: train_encoder.config_text.7
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{validation_fraction: 1.5}'
  stderr_has: validation_fraction
- id: train_encoder.config_text.8
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{batch_size: 0}'
  stderr_has: batch_size
- id: train_encoder.config_text.9
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{height_min_m: 2.0, height_max_m: 1.0}'
  stderr_has: height_min_m
- id: train_encoder.config_text.10
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{epoch: 3}'
  stderr_has: unknown key
- id: train_encoder.config_text.11
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{epochs: 3, epochs: 4}'
  stderr_has: duplicate
- id: train_encoder.config_text.12
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config_text
  - '{render_width: 5}'
  stderr_has: render_width
- id: train_encoder.config_missing
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config
  - '{dir}/c.yaml'
  stderr_has: --config
- id: train_encoder.config_malformed
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config
  - '{dir}/c.yaml'
  stderr_has: malformed
  files:
    c.yaml: 'epochs: [3

      '
- id: train_encoder.config_not_utf8
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --config
  - '{dir}/c.yaml'
  stderr_has: UTF-8
  files:
    c.yaml: hex:65706f6368733a2033202320636166e90a
- id: train_encoder.threads_zero
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --threads
  - '0'
  stderr_has: --threads
- id: train_encoder.dtype_bad
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/enc'
  - --tower_dtype
  - int8
- id: train_encoder.out_under_file
  category: flag
  expect_exit: 2
  argv:
  - train-encoder
  - --out_dir
  - '{dir}/afile/enc'
  stderr_has: --out_dir
  files:
    afile: 'x

      '
- id: heatmap.description_empty
  category: flag
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --out
  - '{dir}/h.png'
  - --description
  - ' '
  stderr_has: --description
- id: heatmap.description_long
  category: flag
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --out
  - '{dir}/h.png'
  - --description
  - xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx
  stderr_has: --description
- id: heatmap.frames_zero
  category: flag
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --out
  - '{dir}/h.png'
  - --description
  - a sofa
  - --frames
  - '0'
  stderr_has: --frames
- id: heatmap.frames_huge
  category: flag
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --out
  - '{dir}/h.png'
  - --description
  - a sofa
  - --frames
  - '1000000'
  stderr_has: --frames
- id: heatmap.out_suffix
  category: flag
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --description
  - a sofa
  - --out
  - '{dir}/h.jpg'
  stderr_has: --out
- id: heatmap.out_under_file
  category: flag
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --description
  - a sofa
  - --out
  - '{dir}/afile/h.png'
  stderr_has: --out
  files:
    afile: 'x

      '
- id: argparse.unknown_command
  category: flag
  expect_exit: 2
  argv:
  - fly-away
- id: argparse.unknown_flag
  category: flag
  expect_exit: 2
  argv:
  - run
  - --iterations
  - '5'
- id: argparse.missing_required
  category: flag
  expect_exit: 2
  argv:
  - render
  - --out
  - '{dir}/v.png'
