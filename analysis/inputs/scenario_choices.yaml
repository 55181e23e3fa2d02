# Written by build_corpus.py; see its docstring.
- id: choice.scene.0
  category: choice
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{scene: spaceship}'
  stderr_has: scene
- id: choice.scene.1
  category: choice
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{scene: Cottage}'
  stderr_has: scene
- id: choice.director.backend.2
  category: choice
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{director: {backend: gpt5}}'
  stderr_has: backend
- id: choice.perception.encoder.3
  category: choice
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{perception: {encoder: clip}}'
  stderr_has: encoder
- id: choice.perception.lit_tower_dtype.4
  category: choice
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
  - '{perception: {lit_tower_dtype: float16}}'
  stderr_has: lit_tower_dtype
- id: choice.refinement.oracle.kind.5
  category: choice
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {oracle: {kind: human}}}'
  stderr_has: kind
- id: choice.planning.solver.solver.6
  category: choice
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{planning: {solver: {solver: gurobi}}}'
  stderr_has: solver
- id: choice.planning.solver.linear_solver_scaling.7
  category: choice
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{planning: {solver: {linear_solver_scaling: auto}}}'
  stderr_has: linear_solver_scaling
- id: choice.control.solver.8
  category: choice
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{control: {solver: acados}}'
  stderr_has: solver
- id: choice.reconstruction.render_source.9
  category: choice
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{reconstruction: {render_source: nerf}}'
  stderr_has: render_source
- id: choice.reconstruction.pose_graph.robust_kernel.10
  category: choice
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{reconstruction: {pose_graph: {robust_kernel: tukey}}}'
  stderr_has: robust_kernel
- id: choice.planning.vehicle.11
  category: choice
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{planning: {vehicle: crazyflie}}'
  stderr_has: vehicle
- id: choice.control.vehicle.vehicle.12
  category: choice
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{control: {vehicle: {vehicle: no_such_quad}}}'
  stderr_has: vehicle
- id: choice.control.vehicle.vehicle.13
  category: choice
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
  - '{control: {vehicle: {vehicle: ''{repo}/README.md''}}}'
  stderr_has: vehicle
- id: choice.refinement.oracle.reference_embedding_stages.14
  category: choice
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{refinement: {oracle: {reference_embedding_stages: [stage9]}}}'
  stderr_has: reference_embedding_stages
- id: choice.refinement.oracle.reference_embedding_stages.15
  category: choice
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{refinement: {oracle: {reference_embedding_stages: []}}}'
  stderr_has: reference_embedding_stages
- id: choice.refinement.oracle.reference_embedding_grids.16
  category: choice
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{refinement: {oracle: {reference_embedding_grids: [0]}}}'
  stderr_has: reference_embedding_grids
- id: choice.refinement.algorithm.17
  category: choice
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{refinement: {algorithm: simulated_annealing}}'
  stderr_has: algorithm
- id: choice.perception.lit_heads_dir.18
  category: choice
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{perception: {lit_heads_dir: /nonexistent/heads}}'
  stderr_has: lit_heads_dir
- id: choice.director.chat_base_url.19
  category: choice
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{director: {chat_base_url: ''ftp://example.com''}}'
  stderr_has: chat_base_url
