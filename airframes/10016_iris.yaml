# hilsim-autopilot airframe: 3DR Iris quad (wide front) (PX4 SYS_AUTOSTART 10016,
# PX4's none_iris / gazebo-classic iris airframe). See 4001_x500.yaml for the keys.
airframe:
  id: 10016
  name: iris
  description: 3DR Iris, quad with a wide front, 10" props
  rotors:
    - {position_m: [0.13, 0.22, 0.0], spin: ccw}      # 1 front-right
    - {position_m: [-0.13, -0.20, 0.0], spin: ccw}    # 2 rear-left
    - {position_m: [0.13, -0.22, 0.0], spin: cw}      # 3 front-left
    - {position_m: [-0.13, 0.20, 0.0], spin: cw}      # 4 rear-right
  motors:
    max_thrust_n: 7.07
    idle_speed_ratio: 0.09
    moment_coefficient_m: 0.06
    time_constant_s: 0.02
  rate_loop_inertia_kg_m2: [0.0291, 0.0291, 0.0552]
parameters:
  MPC_THR_HOVER: 0.53
