# 100 x500s, engine only (no autopilot), in worlds/obstacles.xml: the live
# view's fleet benchmark (docs/web.md "Measured"):
#   hilsim run scenarios/fleet100_view.yaml --web 8080
#   node test/node/web_fps.js --url http://127.0.0.1:8080/ --quality auto
scenario: {name: fleet-100-view, sim_rate_hz: 250, sync: simulator-driven, executor: sharded, shards: 2, seed: 5}
world:
  file: obstacles.xml
vehicles:
  - {name: e, model: x500, count: 100, formation: {shape: grid, spacing_m: 3, columns: 10}, companion: none, link: {kind: none}}
ground_stations: []
