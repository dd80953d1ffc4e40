S# A 15-vehicle fleet in a 5x3 grid, numbered as `px4 -i 0..14` expects:
# sysid N+1, simulator port 4560+N, companion port 14540+N.
scenario:
  name: fleet-15
  sim_rate_hz: 250
  sync: lockstep
  executor: threads      # a thread per vehicle; use `sharded` for 100+
  seed: 15
vehicles:
  - name: uav
    model: x500
    count: 15
    formation: {shape: grid, spacing_m: 4, columns: 5}
    link: {kind: px4-sitl}
ground_stations:
  - udp:127.0.0.1:14550
