# hilsim-autopilot airframe: Holybro X500 quad-X (PX4 SYS_AUTOSTART 4001).
# What the flight software knows about the vehicle it flies, as a PX4 user
# sets it up: the rotor layout in PX4 motor order, the motors' thrust scale,
# the rate loop's inertia scale and the gains. Nothing here is read from the
# simulator; a model that differs from these numbers is flown all the same
# (the hover-thrust estimator and the integrators take up the difference).
# Frames: body FRD (x forward, y right, z down) about the centre of mass.
airframe:
  id: 4001
  name: x500
  description: Holybro X500 V2, quad-X, 10" props
  rotors:                                   # PX4 motor order; spin seen from above
    - {position_m: [0.174, 0.174, 0.0], spin: ccw}    # 1 front-right
    - {position_m: [-0.174, -0.174, 0.0], spin: ccw}  # 2 rear-left
    - {position_m: [0.174, -0.174, 0.0], spin: cw}    # 3 front-left
    - {position_m: [-0.174, 0.174, 0.0], spin: cw}    # 4 rear-right
  motors:
    max_thrust_n: 8.55              # per rotor at full command (bench test of the motor/prop)
    idle_speed_ratio: 0.15          # rotor speed at zero command / at full command (ESC idle)
    moment_coefficient_m: 0.016     # prop reaction torque per newton of thrust
    time_constant_s: 0.02           # spin-up, for the docs and tuning only
  rate_loop_inertia_kg_m2: [0.0217, 0.0217, 0.040]   # torque scale of the rate loop
parameters:                         # PX4-style, applied over the defaults
  MPC_THR_HOVER: 0.59
