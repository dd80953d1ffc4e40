# A real PX4 board (SYS_HITL=1, airframe "HIL Quadcopter X") on USB serial.
# The simulator drives the timing: HIL_SENSOR at 250 Hz from an absolute-time
# loop; the board's actuator outputs are held between updates. No ground
# truth is sent (HIL_STATE_QUATERNION would overwrite the board's estimates).
# QGroundControl talks to the board through hilsim's router on UDP 14550.
scenario:
  name: x500-px4-hitl
  sim_rate_hz: 1000
  sync: simulator-driven
  seed: 1
vehicles:
  - name: board
    model: x500
    sensors: {imu: {rate_hz: 250}}
    link: {kind: px4-hitl, device: /dev/ttyACM0, baud: 921600, rate_hz: 250}
    # a lossy, slow cable or radio to the board, each way (docs/protocols/hil-links.md):
    # link: {kind: px4-hitl, device: /dev/ttyACM0, impair: {loss_pct: 1, latency_ms: 2, jitter_ms: 1}}
ground_stations:
  - udp:127.0.0.1:14550
