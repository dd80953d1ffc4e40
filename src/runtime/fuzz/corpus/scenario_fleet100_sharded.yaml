S# 100 vehicles on 2 cores: the sharded executor puts 50 vehicles on each
# of two threads (epoll-driven), instead of a thread per vehicle.
scenario:
  name: fleet-100
  sim_rate_hz: 250
  sync: lockstep
  executor: sharded
  shards: 2
  seed: 100
vehicles:
  - name: uav
    model: x500
    count: 100
    formation: {shape: grid, spacing_m: 3, columns: 10}
    companion: none
    link: {kind: px4-sitl}
ground_stations:
  - udp:127.0.0.1:14550
