# hilsim-autopilot airframe: 3DR Iris quad (wide front) (PX4 SYS_AUTOSTART 10016,
# PX4's none_iris): the same geometry, yaw moment and thrust law PX4's own
# airframe file gives (CA_ROTORn_PX/PY/KM, THR_MDL_FAC 0). See 4001_x500.yaml
# for the keys.
airframe:
  id: 10016
  name: iris
  description: 3DR Iris, quad with a wide front, 10" props
  rotors:
    - {position_m: [0.1515, 0.245, 0.0], spin: ccw}     # 1 front-right
    - {position_m: [-0.1515, -0.1875, 0.0], spin: ccw}  # 2 rear-left
    - {position_m: [0.1515, -0.245, 0.0], spin: cw}     # 3 front-left
    - {position_m: [-0.1515, 0.1875, 0.0], spin: cw}    # 4 rear-right
  motors:
    max_thrust_n: 7.89
    idle_speed_ratio: 0.09
    thrust_model_factor: 0.0        # thrust linear in the command (PX4 THR_MDL_FAC)
    moment_coefficient_m: 0.05
    time_constant_s: 0.02
  rate_loop_inertia_kg_m2: [0.0291, 0.0291, 0.0552]
parameters:
  MPC_THR_HOVER: 0.5
