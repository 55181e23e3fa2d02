# The CPC quadrotor used by the TOGT planner (Qin et al., ICRA 2024;
# FSC-Lab/TOGT-Planner at 6707d3a, MIT licence): mass 0.85 kg, inertia
# diag(0.001, 0.001, 0.0017), arm 0.15 m at beta 45 deg, torque coefficient
# 0.05, rotor thrust 0 .. 6.879 N, body rates 15/15/3 rad/s, gravity 9.8066.
# These facts were read from ../shared/benchmarks/togt/cpc_quad.yaml.
# Rotor positions follow the mixing matrix T_bm given in that file's comment
# (rows: thrust, x-torque = y_i, y-torque = -x_i, z-torque = 0.05 * spin_i),
# i.e. +-0.15 m in x and y.
# Not in the source, our assumptions: motor time constant 0.033 s, linear
# drag as below, collision radius 0.25 m, rotor radius 0.0635 m.
name: cpc_quad
mass_kg: 0.85
gravity_m_s2: 9.8066
inertia_kgm2: [0.001, 0.001, 0.0017]
rotor_positions_m: [[0.15, 0.15], [0.15, -0.15], [-0.15, -0.15], [-0.15, 0.15]]
rotor_spin: [1.0, -1.0, 1.0, -1.0]
arm_length_m: 0.15
rotor_radius_m: 0.0635
rotor_thrust_min_n: 0.0
rotor_thrust_max_n: 6.879
torque_coefficient_m: 0.05
motor_time_constant_s: 0.033
linear_drag_n_s_m: [0.05, 0.05, 0.08]
body_rate_max_rad_s: [15.0, 15.0, 3.0]
collision_radius_m: 0.25
