# The case study three times at once: three x500s, each with its gimballed
# downward camera, over worlds/landing_fleet.xml (pads at east 0, 30 and 60
# m), each starting 2 m S and 6 m W of its pad; three reference autopilots
# (hilsim-autopilot -i 0..2: TCP 4560+i, companion link UDP 14540+i), three
# hilsim-companion -i 0..2 and one ground station that uploads each vehicle
# its own plan. scripts/case_study_fleet.sh runs it all.
scenario:
  name: vision-landing-fleet
  origin: {lat_deg: 47.397742, lon_deg: 8.545594, alt_m: 488.0}
  sim_rate_hz: 250
  sync: lockstep
  speed: 1
  seed: 8
environment:
  wind: {mean_ned_m_s: [1.0, 0.5, 0.0], turbulence: {enabled: true, wind_speed_20ft_m_s: 2.0}}
vehicles:
  - name: x500_0
    model: x500
    companion: none   # the companion talks to the autopilot's own onboard link (UDP 14540+i), as with PX4
    pose: {north_m: -2.0, east_m: -6.0}
    link: {kind: px4-sitl, port: 4560, timeout_s: 2.0, route_mavlink: true}
    cameras:
      - {name: down, width: 640, height: 480, fov_deg: 60, rate_hz: 15, position_frd_m: [0, 0, 0.1],
         gimbal: {mode: stabilized, pitch_deg: -90}}
  - name: x500_1
    model: x500
    companion: none   # the companion talks to the autopilot's own onboard link (UDP 14540+i), as with PX4
    pose: {north_m: -2.0, east_m: 24.0}
    link: {kind: px4-sitl, port: 4561, timeout_s: 2.0, route_mavlink: true}
    cameras:
      - {name: down, width: 640, height: 480, fov_deg: 60, rate_hz: 15, position_frd_m: [0, 0, 0.1],
         gimbal: {mode: stabilized, pitch_deg: -90}}
  - name: x500_2
    model: x500
    companion: none   # the companion talks to the autopilot's own onboard link (UDP 14540+i), as with PX4
    pose: {north_m: -2.0, east_m: 54.0}
    link: {kind: px4-sitl, port: 4562, timeout_s: 2.0, route_mavlink: true}
    cameras:
      - {name: down, width: 640, height: 480, fov_deg: 60, rate_hz: 15, position_frd_m: [0, 0, 0.1],
         gimbal: {mode: stabilized, pitch_deg: -90}}
ground_stations:
  - udp:127.0.0.1:14550
world:
  file: landing_fleet.xml
