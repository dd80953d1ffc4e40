# The case study's field (paper §6): one x500 on worlds/landing.xml, a pad
# of concentric rings at the origin, starting 2 m S and 6 m W of it.
# Flown by the reference autopilot (hilsim-autopilot -i 0) or PX4 SITL.
# Its downward camera's frames: hilsim-camera shm /hilsim-x500_0-down
scenario:
  name: landing-world
  sim_rate_hz: 250
  sync: lockstep
  seed: 11
vehicles:
  - name: x500_0
    model: x500
    pose: {north_m: -2.0, east_m: -6.0}
    link: {kind: px4-sitl, timeout_s: 2.0}
    sensors:
      rangefinder: {enabled: true}
    # the case study's camera: gimballed, straight down, 640x480 at 15 Hz
    cameras:
      - {name: down, width: 640, height: 480, fov_deg: 60, rate_hz: 15, position_frd_m: [0, 0, 0.1],
         gimbal: {mode: stabilized, pitch_deg: -90}, depth: uint16_mm}
ground_stations:
  - udp:127.0.0.1:14550
world:
  file: landing.xml
  areas:
    - {name: pad, center_ned_m: [0, 0, -1], size_m: [2, 2, 2]}
