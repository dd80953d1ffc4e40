# The paper's case study (§6): vision-guided precision landing. One x500 with
# a gimballed downward camera (640x480, 15 Hz) over worlds/landing.xml, a pad
# of concentric rings at the origin; it starts 2 m S and 6 m W of the pad.
# A ground station uploads scenarios/vision_landing.plan (takeoff to 12 m, a
# waypoint, the approach point 2 m N and 6 m E of the pad, a precision land)
# and hilsim-companion, which sees only the camera's frames and the
# autopilot's MAVLink, guides the landing. Wind and turbulence on.
#   scripts/demo.sh                         # all of it, headless, with the result
#   hilsim run scenarios/vision_landing.yaml    # by hand: then the autopilot, the companion, a GCS
# The autopilot: hilsim-autopilot -i 0 --gcs none (its MAVLink routed by hilsim
# to UDP 14550; companion link UDP 14540), or PX4 SITL with
# `link: {kind: px4-sitl, route_mavlink: false}` (docs/case-study.md).
scenario:
  name: vision-landing
  origin: {lat_deg: 47.397742, lon_deg: 8.545594, alt_m: 488.0}
  sim_rate_hz: 250
  sync: lockstep
  speed: 1            # real time: the companion and the ground station run on wall time
  seed: 6
environment:
  wind: {mean_ned_m_s: [1.0, 0.5, 0.0], turbulence: {enabled: true, wind_speed_20ft_m_s: 2.0}}
vehicles:
  - name: x500_0
    model: x500
    companion: none   # the companion talks to the autopilot's own onboard link (UDP 14540+i), as with PX4
    pose: {north_m: -2.0, east_m: -6.0}
    link: {kind: px4-sitl, timeout_s: 2.0, route_mavlink: true}
    sensors:
      rangefinder: {enabled: true}
    cameras:
      - {name: down, width: 640, height: 480, fov_deg: 60, rate_hz: 15, position_frd_m: [0, 0, 0.1],
         gimbal: {mode: stabilized, pitch_deg: -90}}
ground_stations:
  - udp:127.0.0.1:14550
world:
  file: landing.xml
