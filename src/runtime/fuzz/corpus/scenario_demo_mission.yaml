S# The main job's scenario: three x500s in lockstep, flown by three
# hilsim-autopilot instances (-i 0..2 connect to 4560..4562), with their
# MAVLink traffic routed by hilsim to a ground station on UDP 14550.
scenario:
  name: demo-mission
  sim_rate_hz: 250
  sync: lockstep
  speed: 2            # twice real time: the scripted GCS, like QGroundControl, runs on wall time
  seed: 42
environment:
  wind: {mean_ned_m_s: [2.0, 1.0, 0.0], turbulence: {enabled: true, wind_speed_20ft_m_s: 3.0}}
vehicles:
  - name: uav
    model: x500
    count: 3
    formation: {shape: line, spacing_m: 8}
    companion: none
    link: {kind: px4-sitl, timeout_s: 2.0, route_mavlink: true}  # the autopilots run with --gcs none
ground_stations:
  - udp:127.0.0.1:14550
