S# One x500 flown by an unmodified PX4 SITL build (or hilsim-autopilot -i 0).
#   hilsim run scenarios/x500_px4_sitl.yaml --px4 PX4-Autopilot/build/px4_sitl_default
# starts PX4 for you (none_iris airframe + scenarios/px4/x500.env parameters);
# or start it by hand after hilsim (docs/autopilots/px4.md):
#   set -a; . scenarios/px4/x500.env; set +a
#   PX4_SYS_AUTOSTART=10016 PX4_SIM_MODEL=none_iris px4 -d -i 0 <build>/etc   # in a scratch dir with an etc link
# PX4 connects to TCP 4560; QGroundControl listens on UDP 14550 and hears PX4
# itself (PX4's own MAVLink, UDP 18570 -> 14550): hilsim does not relay the
# simulator link (route_mavlink is off for PX4 SITL).
scenario:
  name: x500-px4-sitl
  origin: {lat_deg: 47.397742, lon_deg: 8.545594, alt_m: 488.0}
  sim_rate_hz: 250
  sync: lockstep
  duration_s: 0          # until Ctrl-C
  speed: 1.0             # real time, like Gazebo; 0 = as fast as PX4 can go
  seed: 1
environment:
  wind: {mean_ned_m_s: [1.5, 0.5, 0.0], turbulence: {enabled: true, wind_speed_20ft_m_s: 2.0}}
vehicles:
  - name: x500
    model: x500
    pose: {north_m: 0, east_m: 0, yaw_deg: 0}
    link: {kind: px4-sitl, port: 4560}
ground_stations:
  - udp:127.0.0.1:14550
