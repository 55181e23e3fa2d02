# acdc_drake default vehicle: a small indoor camera quadrotor (~0.65 kg,
# 5-inch-class frame, 0.125 m arms in an "x" layout).  Values are our own
# round numbers typical of such a vehicle, not a measured airframe.
name: indoor_quad
mass_kg: 0.65
gravity_m_s2: 9.81
inertia_kgm2: [0.0021, 0.0021, 0.0037]
# Rotor centres in the body frame (x forward, y left, z up), metres, and
# the sign of each rotor's reaction (yaw) torque per newton of thrust.
rotor_positions_m: [[0.0884, 0.0884], [0.0884, -0.0884], [-0.0884, -0.0884], [-0.0884, 0.0884]]
rotor_spin: [1.0, -1.0, 1.0, -1.0]
arm_length_m: 0.125
rotor_radius_m: 0.0635
rotor_thrust_min_n: 0.15
rotor_thrust_max_n: 4.0   # thrust-to-weight 2.5
torque_coefficient_m: 0.016  # rotor drag torque = coefficient * thrust
motor_time_constant_s: 0.025
linear_drag_n_s_m: [0.10, 0.10, 0.18]  # body-frame linear drag coefficients
body_rate_max_rad_s: [6.0, 6.0, 3.0]
collision_radius_m: 0.2  # sphere that must stay clear of obstacles
