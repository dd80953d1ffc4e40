S# Three vehicles of two types: two quadrotors and a ground rover.
# Instances 0..2: PX4 connects on 4560..4562 (px4 -i N), sysids 1..3,
# companions on UDP 14540..14542.
scenario:
  name: mixed-fleet
  sim_rate_hz: 500
  sync: lockstep
  seed: 7
vehicles:
  - name: alpha
    model: x500
    link: {kind: px4-sitl}
  - name: bravo
    model: iris
    pose: {east_m: 4}
    link: {kind: px4-sitl}
  - name: rover
    model: rover
    pose: {east_m: -4, yaw_deg: 90}
    sensors: {airspeed: {enabled: false}}
    link: {kind: px4-sitl}
ground_stations:
  - udp:127.0.0.1:14550
