# F550-class "+" hexacopter (DJI F550 frame, 550 mm wheelbase, 10" props).
# Figures: CTU-MRS multirotor simulator f550 config; RotorS/AirSim for torque ratio.
name: f550
mass: 2.1                     # kg, all-up without payload
arm_length: 0.275             # m, centre to rotor axis
inertia: [0.025, 0.025, 0.047]  # kg m^2, body-frame diagonal (FLU)
thrust_constant: 1.11e-5      # N/(rad/s)^2 -> 10.0 N per rotor at omega_max
torque_ratio: 0.0145          # m, yaw reaction torque / thrust
omega_min: 95.0               # rad/s, idle (~900 RPM)
omega_max: 950.0              # rad/s (~9070 RPM)
motor_time_constant: 0.03     # s, first-order motor lag
drag_linear: [0.3, 0.3, 0.1]      # N/(m/s), body axes (rotor drag, grows with speed)
drag_quadratic: [0.03, 0.03, 0.06]  # N/(m/s)^2, body axes (frame form drag)
drag_angular: [0.002, 0.002, 0.003]  # N m/(rad/s)
radius: 0.40                  # m, collision disc: arm + propeller radius
height: 0.10                  # m, collision disc thickness
gear_height: 0.20             # m, hub (centre of mass) to the ground when resting on the gear
gear_radius: 0.15             # m, landing-gear feet from the hub axis
