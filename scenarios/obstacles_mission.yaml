# Three x500s flown by the reference autopilot (hilsim-autopilot -i 0..2) in
# worlds/obstacles.xml, the world in-process: collisions are found at the
# sim rate and each hit is logged ("collision: hit 'wall_east' ...").
#   hilsim run scenarios/obstacles_mission.yaml &
#   for i in 0 1 2; do hilsim-autopilot -i $i --gcs none & done
scenario:
  name: obstacles-mission
  sim_rate_hz: 250
  sync: lockstep
  speed: 1
  seed: 7
vehicles:
  - name: uav
    model: x500
    count: 3
    formation: {shape: line, spacing_m: 8}
    link: {kind: px4-sitl, timeout_s: 2.0, route_mavlink: true}
ground_stations:
  - udp:127.0.0.1:14550
world:
  file: obstacles.xml
  objects:
    # a van driving a loop south of the poles, and a swinging gate
    - name: van
      shape: box
      size_m: [4.5, 2.0, 2.0]
      position_ned_m: [-22, 0, -1.0]
      rgba: [0.9, 0.9, 0.95, 1]
      motion: {type: path, waypoints_ned_m: [[-22, -15, -1], [-22, 15, -1], [-30, 15, -1], [-30, -15, -1]], speed_m_s: 4}
    - name: gate
      shape: box
      size_m: [3.0, 0.1, 2.0]
      position_ned_m: [10, -12, -1.0]
      rgba: [0.2, 0.4, 0.8, 1]
      motion: {type: swing, amplitude_deg: 80, period_s: 10}
  sounds:
    - {name: siren, attached_to: van, power_w: 0.05}
  areas:
    - {name: platform_zone, center_ned_m: [-8, 15, -3], size_m: [4, 4, 3]}
