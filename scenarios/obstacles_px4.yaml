# PX4 SITL (unmodified px4_sitl_default) flying an x500 in worlds/obstacles.xml.
#   hilsim run scenarios/obstacles_px4.yaml --px4 PX4_BUILD
# or start PX4 by hand with scenarios/px4/x500.env (docs/autopilots/px4.md).
scenario:
  name: obstacles-px4
  sim_rate_hz: 250
  sync: lockstep
  seed: 3
vehicles:
  - name: x500_0
    model: x500
    link: {kind: px4-sitl}
ground_stations:
  - udp:127.0.0.1:14550
world:
  file: obstacles.xml
