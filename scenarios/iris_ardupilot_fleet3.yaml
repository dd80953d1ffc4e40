# Three ArduCopter SITL instances on the JSON physics link, launched by hilsim:
#   hilsim run scenarios/iris_ardupilot_fleet3.yaml --ardupilot ARDUPILOT_DIR
# starts arducopter -I 0..2 (servo packets to UDP 9002, 9012, 9022; MAVLink on
# TCP 5760, 5770, 5780; SYSID_THISMAV 1..3), each with ArduPilot's copter.parm
# and scenarios/ardupilot/iris.parm (docs/autopilots/ardupilot.md). A ground
# station connects to each TCP port (QGroundControl: one TCP link per vehicle).
scenario:
  name: iris-ardupilot-fleet3
  sim_rate_hz: 1200
  seed: 4
vehicles:
  - name: copter
    model: iris
    count: 3
    formation: {shape: line, spacing_m: 6}
    companion: none
    sensors: {imu: {rate_hz: 1200}, magnetometer: {rate_hz: 100}, barometer: {rate_hz: 50}, gps: {rate_hz: 10}}
    link: {kind: ardupilot-json}
ground_stations: []
