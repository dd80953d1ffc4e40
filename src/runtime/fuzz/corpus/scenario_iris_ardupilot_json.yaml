S# ArduCopter SITL on the JSON physics backend, with ArduPilot's SITL defaults
# and scenarios/ardupilot/iris.parm (the iris is a quad X; copter.parm says plus):
#   arducopter --model JSON:127.0.0.1 -I0 \
#     --defaults Tools/autotest/default_params/copter.parm,scenarios/ardupilot/iris.parm
# (docs/autopilots/ardupilot.md; sim_vehicle.py -f JSON:127.0.0.1 --add-param-file ... does the same)
# ArduPilot sends servo packets to UDP 9002 and asks for 1200 Hz physics;
# hilsim answers each with one JSON state line. ArduPilot's own MAVLink
# stays on its serial ports (TCP 5760), separate from this link.
scenario:
  name: iris-ardupilot-json
  sim_rate_hz: 1200
  seed: 1
vehicles:
  - name: copter
    model: iris
    sensors: {imu: {rate_hz: 1200}, magnetometer: {rate_hz: 100}, barometer: {rate_hz: 50}, gps: {rate_hz: 10}}
    link: {kind: ardupilot-json, port: 9002}
ground_stations: []
