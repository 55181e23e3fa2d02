"""Execution (paper Sec. IV): the quadrotor plant, the MPCC controller, the
hardware-in-the-loop-style rig and the onboard footage.

- `vehicle`: vehicle YAML files (models/vehicle/) and the rotor mixer.
- `dynamics`: batched numpy quadrotor dynamics (the pure core).
- `plant.QuadrotorPlant`: the plant as a Drake LeafSystem.
- `reference`: PiecewisePolynomial references and analytic test curves.
- `mpcc.MpccSolver`: the real-time-iteration MPCC (one OSQP QP per step).
- `mpcc_nlp.MpccNlpSolver`: the same MPCC as a full nonlinear program
  solved by IPOPT (`ControllerConfig.solver = "ipopt_nlp"`);
  `mpcc_nlp.make_mpcc_solver` picks the core the config names.
- `controller.MpccController`: the controller LeafSystem with its observer
  and the hover-and-land fallback (`fallback`), their memory in the Context.
- `flight`: the closed loop (`add_closed_loop`, shared by `fly`, the
  mission and the benches), the hardware-like rig and its randomised
  variation (`FlightVariation`), and the flight metrics.
- `visual`, `footage`, `figures`: the shipped vehicle model, Meshcat replay,
  onboard MP4 and PNG figures.
"""
