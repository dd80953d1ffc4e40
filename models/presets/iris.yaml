# 3DR Iris quadrotor, matched to what PX4's own iris airframe (10016
# none_iris, the one `make px4_sitl none_iris` flies against a MAVLink
# simulator) assumes: its rotor geometry and yaw moment (CA_ROTORn_PX/PY/KM),
# thrust linear in the motor command (THR_MDL_FAC 0, as jMAVSim's motors)
# and a hover at MPC_THR_HOVER's default 0.5 at PX4's default home (488 m).
# Mass and inertia from the PX4 Gazebo Classic iris. PX4 motor order: 1
# front-right CCW, 2 rear-left CCW, 3 front-left CW, 4 rear-right CW.
# Keys: see x500.yaml.
type: multirotor
name: iris
description: 3DR Iris as PX4's none_iris airframe expects it, quad (wide front), PX4 motor order
integrator: rk4
mass_kg: 1.535
inertia_kg_m2: [0.029125, 0.029125, 0.055225]
motor:
  thrust_coefficient_n_s2: 6.52e-6          # 7.89 N per rotor at full command: hover 0.50 at 488 m
  moment_coefficient_m: 0.05                # PX4 CA_ROTORn_KM
  omega_min_rad_s: 100.0
  omega_max_rad_s: 1100.0
  thrust_model_factor: 0.0                  # thrust linear in the command (PX4 THR_MDL_FAC 0)
  time_constant_up_s: 0.0125
  time_constant_down_s: 0.025
  rotor_drag_coefficient: 1.75e-4
rotors:
  - {label: M1 front-right, position_m: [0.1515, 0.245, 0.0], spin: ccw}
  - {label: M2 rear-left, position_m: [-0.1515, -0.1875, 0.0], spin: ccw}
  - {label: M3 front-left, position_m: [0.1515, -0.245, 0.0], spin: cw}
  - {label: M4 rear-right, position_m: [-0.1515, 0.1875, 0.0], spin: cw}
drag:
  quadratic_n_s2_m2: [0.04, 0.04, 0.08]
ground_contact:
  points_m:
    - [0.1, 0.1, 0.1]
    - [-0.1, 0.1, 0.1]
    - [0.1, -0.1, 0.1]
    - [-0.1, -0.1, 0.1]
    # motor tops: keep a vehicle that flips over from sinking through the ground
    - [0.1515, 0.245, -0.05]
    - [-0.1515, -0.1875, -0.05]
    - [0.1515, -0.245, -0.05]
    - [-0.1515, 0.1875, -0.05]
  stiffness_n_m: 2500.0
  damping_n_s_m: 60.0
  friction_coefficient: 0.6
  viscous_friction_n_s_m: 1.0
