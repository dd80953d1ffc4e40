S# 1000 vehicles, engine only: no autopilot link, the Simulation Engine steps
# every vehicle with all its sensors at 250 Hz in real time (simulator-driven),
# 500 vehicles on each of two shard threads. The whole-run fleet figure of
# docs/performance.md (`hilsim run scenarios/fleet1000_engine.yaml`; CPU and
# memory from /proc, start-up time from the log). Motors idle: the vehicles
# sit on the ground and their sensors run as in flight.
scenario:
  name: fleet-1000-engine
  sim_rate_hz: 250
  sync: simulator-driven
  executor: sharded
  shards: 2
  seed: 1000
  duration_s: 30
vehicles:
  - name: e
    model: x500
    count: 1000
    formation: {shape: grid, spacing_m: 3, columns: 40}
    companion: none
    link: {kind: none}
ground_stations: []
