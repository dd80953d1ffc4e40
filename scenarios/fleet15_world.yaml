# Fifteen x500s in one world (worlds/obstacles.xml), lockstep, in a 5 x 3
# grid 4 m apart inside the open square; vehicles also collide with each
# other. Fly them with hilsim-autopilot -i 0..14 or PX4 SITL instances.
scenario:
  name: fleet15-world
  sim_rate_hz: 250
  sync: lockstep
  seed: 15
vehicles:
  - name: uav
    model: x500
    count: 15
    formation: {shape: grid, spacing_m: 4, columns: 5}
    link: {kind: px4-sitl, timeout_s: 2.0}
ground_stations:
  - udp:127.0.0.1:14550
world:
  file: obstacles.xml
  vehicle_collisions: true
