#pragma once
// The simulator side of MAVLink HIL as PX4 reads it (see
// shared/reference/px4-interface.md): sensor data out (HIL_SENSOR,
// HIL_GPS, HIL_STATE_QUATERNION, DISTANCE_SENSOR, HIL_OPTICAL_FLOW,
// SYSTEM_TIME) and actuator commands in (HIL_ACTUATOR_CONTROLS).
//
// HilPublisher turns one vehicle's sensor outputs into frames: body FRD,
// accel as specific force (m/s², at rest z ≈ -9.81), gyro rad/s, mag gauss,
// pressures hPa, temperature °C, fields_updated with PX4's group bits. Its
// time_usec is the simulation time — in lockstep that *is* PX4's clock.
// It owns the sequence counter of its link. No allocation per frame.
//
// Thread safety: none; one publisher per vehicle link, on that link's thread.

#include <cstdint>
#include <optional>

#include "mavlink/frame.h"
#include "geo/geodesy.h"
#include "sim/sensor_suite.h"
#include "sim/vehicle_state.h"

namespace hilsim::runtime {

// HIL_ACTUATOR_CONTROLS, decoded
struct ActuatorCommand {
  std::uint64_t time_usec = 0;
  sim::ActuatorInput input;  // controls as sent; armed from mode bit 128
  bool lockstep = false;  // flags bit 0 (set by PX4 SITL builds)
  std::uint8_t mode = 0;
  double frame_dt_s = 0;  // sim time the autopilot asks for (ArduPilot's 1/frame_rate); 0: to the next IMU sample
};

// nullopt unless the frame is a HIL_ACTUATOR_CONTROLS
std::optional<ActuatorCommand> decode_actuator_controls(const mavlink::Frame& frame);

// sim::sensor_updated bits -> HIL_SENSOR fields_updated (mavlink/hil_sensor_fields.h)
std::uint32_t hil_fields_updated(std::uint32_t updated);

class HilPublisher {
 public:
  // sysid/compid the frames carry (the vehicle's system, component 200 = IMU)
  HilPublisher(std::uint8_t sysid, std::uint8_t compid = 200) : sysid_(sysid), compid_(compid) {}

  // `updated`: the sim::sensor_updated bits of the sensors that produced new
  // values since the last HIL_SENSOR (mapped to fields_updated's groups)
  mavlink::Frame hil_sensor(const sim::SensorOutputs& s, std::uint32_t updated, std::uint64_t time_usec,
                            std::uint8_t id = 0);
  mavlink::Frame hil_gps(const sim::GpsSample& gps, std::uint64_t time_usec, std::uint8_t id = 0);
  // ground truth; never for HITL (it overwrites the board's estimates)
  mavlink::Frame hil_state_quaternion(const sim::KinematicSample& truth, const geo::Geodesy& geodesy,
                                      const Vec3& specific_force_frd_m_s2, const Vec3& wind_ned_m_s,
                                      double air_density_kg_m3, std::uint64_t time_usec);
  mavlink::Frame distance_sensor(const sim::RangeSample& range, std::uint64_t time_usec);
  mavlink::Frame hil_optical_flow(const sim::OpticalFlowSample& flow, std::uint64_t time_usec);
  mavlink::Frame system_time(std::uint64_t unix_time_usec, std::uint64_t boot_time_usec);

  std::uint8_t sysid() const { return sysid_; }

 private:
  std::uint8_t next_seq() { return seq_++; }
  std::uint8_t sysid_, compid_;
  std::uint8_t seq_ = 0;
};

}  // namespace hilsim::runtime
