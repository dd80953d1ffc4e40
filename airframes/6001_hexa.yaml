# hilsim-autopilot airframe: generic hexarotor X (PX4 SYS_AUTOSTART 6001),
# x500 motors on 0.275 m arms. See 4001_x500.yaml for the keys.
airframe:
  id: 6001
  name: hexa
  description: generic hexa-X, PX4 motor order
  rotors:
    - {position_m: [0.0, 0.275, 0.0], spin: cw}           # 1 right
    - {position_m: [0.0, -0.275, 0.0], spin: ccw}         # 2 left
    - {position_m: [0.238157, -0.1375, 0.0], spin: cw}    # 3 front-left
    - {position_m: [-0.238157, 0.1375, 0.0], spin: ccw}   # 4 rear-right
    - {position_m: [0.238157, 0.1375, 0.0], spin: ccw}    # 5 front-right
    - {position_m: [-0.238157, -0.1375, 0.0], spin: cw}   # 6 rear-left
  motors:
    max_thrust_n: 8.55
    idle_speed_ratio: 0.15
    moment_coefficient_m: 0.016
    time_constant_s: 0.02
  rate_loop_inertia_kg_m2: [0.04, 0.04, 0.07]
parameters:
  MPC_THR_HOVER: 0.48
