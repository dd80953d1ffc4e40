S# A fault-injection campaign (docs/reliability.md): three x500s in lockstep,
# flown by three hilsim-autopilot instances (-i 0..2 on 4560..4562, run with
# --gcs none), a ground station on UDP 14550 over a lossy link, and one fault
# per vehicle at a fixed sim time -- the same step on every run:
#   uav1  GPS lost at 40 s for 20 s (the autopilot's failsafe lands it)
#   uav2  rotor 3 down to 60 % of its thrust at 40 s, then a 6 m/s wind shift at 60 s
#   uav3  barometer drifting 0.3 m/s from 40 s, then stuck magnetometer at 70 s
#   hilsim run scenarios/fault_campaign.yaml
#   for i in 0 1 2; do hilsim-autopilot -i $i --gcs none --offboard none & done
scenario:
  name: fault-campaign
  sim_rate_hz: 250
  sync: lockstep
  speed: 2
  seed: 7
environment:
  wind: {mean_ned_m_s: [2.0, 1.0, 0.0], turbulence: {enabled: true, wind_speed_20ft_m_s: 3.0}}
vehicles:
  - name: uav
    model: x500
    count: 3
    formation: {shape: line, spacing_m: 8}
    companion: none
    link: {kind: px4-sitl, timeout_s: 2.0, route_mavlink: true}
ground_stations:
  # a Wi-Fi-grade link: 5 % of the frames lost each way, 20..40 ms late
  - {endpoint: "udp:127.0.0.1:14550", impair: {loss_pct: 5, latency_ms: 20, jitter_ms: 20}}
faults:
  - {vehicle: uav1, at: 40, fault: gps_loss, for: 20}
  - {vehicle: uav2, at: 40, fault: thrust_loss, motor: 3, scale: 0.6}
  - {vehicle: uav2, at: 60, fault: wind_shift, wind_m_s: [0, 6, 0], for: 15}
  - {vehicle: uav3, at: 40, fault: baro_drift, rate_m_s: 0.3, for: 30}
  - {vehicle: uav3, at: 70, fault: mag_stuck, for: 10}
