#include "runtime/hil_messages.h"

#include "mavlink/hil_sensor_fields.h"

#include <algorithm>
#include <cmath>

#include "mavlink/encoder.h"
#include "mavlink/messages.h"

namespace hilsim::runtime {
namespace {

template <class T>
T clamp_round(double v) {
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  if (!std::isfinite(v)) return 0;
  return static_cast<T>(std::clamp(std::round(v), lo, hi));
}

}  // namespace

std::optional<ActuatorCommand> decode_actuator_controls(const mavlink::Frame& frame) {
  mavlink::HilActuatorControls m;
  if (!mavlink::unpack(frame, m)) return std::nullopt;
  ActuatorCommand c;
  c.time_usec = m.time_usec;
  c.mode = m.mode;
  c.lockstep = (m.flags & 1u) != 0;
  c.input.armed = (m.mode & 128u) != 0;
  for (std::size_t i = 0; i < c.input.controls.size(); ++i) {
    const float v = m.controls[i];
    // a NaN from a broken autopilot must not reach the dynamics
    c.input.controls[i] = std::isfinite(v) ? std::clamp(static_cast<double>(v), -1.0, 1.0) : 0.0;
  }
  return c;
}

std::uint32_t hil_fields_updated(std::uint32_t updated) {
  namespace f = mavlink::hil_sensor_fields;
  std::uint32_t bits = 0;
  if (updated & sim::sensor_updated::kImu) bits |= f::kAccel | f::kGyro;
  if (updated & sim::sensor_updated::kMag) bits |= f::kMag;
  if (updated & sim::sensor_updated::kBaro) bits |= f::kBaro;
  if (updated & sim::sensor_updated::kAirspeed) bits |= f::kDiffPressure;
  return bits;
}

mavlink::Frame HilPublisher::hil_sensor(const sim::SensorOutputs& s, std::uint32_t updated, std::uint64_t time_usec,
                                        std::uint8_t id) {
  mavlink::HilSensor m;
  m.time_usec = time_usec;
  m.xacc = static_cast<float>(s.imu.accel_frd_m_s2.x());
  m.yacc = static_cast<float>(s.imu.accel_frd_m_s2.y());
  m.zacc = static_cast<float>(s.imu.accel_frd_m_s2.z());
  m.xgyro = static_cast<float>(s.imu.gyro_frd_rad_s.x());
  m.ygyro = static_cast<float>(s.imu.gyro_frd_rad_s.y());
  m.zgyro = static_cast<float>(s.imu.gyro_frd_rad_s.z());
  m.xmag = static_cast<float>(s.mag.field_frd_gauss.x());
  m.ymag = static_cast<float>(s.mag.field_frd_gauss.y());
  m.zmag = static_cast<float>(s.mag.field_frd_gauss.z());
  m.abs_pressure = static_cast<float>(s.baro.pressure_hpa);
  m.diff_pressure = static_cast<float>(s.airspeed.diff_pressure_hpa);
  m.pressure_alt = static_cast<float>(s.baro.pressure_altitude_m);
  m.temperature = static_cast<float>(s.baro.temperature_c);
  m.fields_updated = hil_fields_updated(updated);
  m.id = id;
  return mavlink::pack(m, sysid_, compid_, next_seq());
}

mavlink::Frame HilPublisher::hil_gps(const sim::GpsSample& g, std::uint64_t time_usec, std::uint8_t id) {
  mavlink::HilGps m;
  m.time_usec = time_usec;
  m.fix_type = static_cast<std::uint8_t>(g.fix_type);
  m.lat = clamp_round<std::int32_t>(g.lat_deg * 1e7);
  m.lon = clamp_round<std::int32_t>(g.lon_deg * 1e7);
  m.alt = clamp_round<std::int32_t>(g.alt_msl_m * 1e3);
  m.eph = clamp_round<std::uint16_t>(std::max(g.eph_m, 0.01) * 100);
  m.epv = clamp_round<std::uint16_t>(std::max(g.epv_m, 0.01) * 100);
  m.vel = clamp_round<std::uint16_t>(g.ground_speed_m_s * 100);
  m.vn = clamp_round<std::int16_t>(g.v_ned_m_s.x() * 100);
  m.ve = clamp_round<std::int16_t>(g.v_ned_m_s.y() * 100);
  m.vd = clamp_round<std::int16_t>(g.v_ned_m_s.z() * 100);
  // course is meaningless when standing still
  m.cog = g.ground_speed_m_s < 0.2 ? 65535 : clamp_round<std::uint16_t>(std::fmod(g.course_deg + 360.0, 360.0) * 100);
  m.satellites_visible = static_cast<std::uint8_t>(std::clamp(g.satellites_visible, 0, 255));
  m.id = id;
  return mavlink::pack(m, sysid_, compid_, next_seq());
}

mavlink::Frame HilPublisher::hil_state_quaternion(const sim::KinematicSample& t, const geo::Geodesy& geodesy,
                                                  const Vec3& f_frd, const Vec3& wind_ned, double rho,
                                                  std::uint64_t time_usec) {
  mavlink::HilStateQuaternion m;
  m.time_usec = time_usec;
  const Quat& q = t.state.q_ned_body;
  m.attitude_quaternion = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                           static_cast<float>(q.z())};
  m.rollspeed = static_cast<float>(t.state.omega_body_rad_s.x());
  m.pitchspeed = static_cast<float>(t.state.omega_body_rad_s.y());
  m.yawspeed = static_cast<float>(t.state.omega_body_rad_s.z());
  const geo::GeodeticPosition g = geodesy.geodetic_from_ned(t.state.p_ned_m);
  m.lat = clamp_round<std::int32_t>(g.lat_deg * 1e7);
  m.lon = clamp_round<std::int32_t>(g.lon_deg * 1e7);
  m.alt = clamp_round<std::int32_t>(g.alt_m * 1e3);
  m.vx = clamp_round<std::int16_t>(t.state.v_ned_m_s.x() * 100);
  m.vy = clamp_round<std::int16_t>(t.state.v_ned_m_s.y() * 100);
  m.vz = clamp_round<std::int16_t>(t.state.v_ned_m_s.z() * 100);
  // airspeed along the body x axis; indicated scales with sqrt(rho / rho0)
  const Vec3 v_air_body = q.conjugate() * (t.state.v_ned_m_s - wind_ned);
  const double tas = std::max(0.0, v_air_body.x());
  m.true_airspeed = clamp_round<std::uint16_t>(tas * 100);
  m.ind_airspeed = clamp_round<std::uint16_t>(tas * std::sqrt(rho / 1.225) * 100);
  m.xacc = clamp_round<std::int16_t>(f_frd.x() / kStandardGravity * 1000);
  m.yacc = clamp_round<std::int16_t>(f_frd.y() / kStandardGravity * 1000);
  m.zacc = clamp_round<std::int16_t>(f_frd.z() / kStandardGravity * 1000);
  return mavlink::pack(m, sysid_, compid_, next_seq());
}

mavlink::Frame HilPublisher::distance_sensor(const sim::RangeSample& r, std::uint64_t time_usec) {
  mavlink::DistanceSensor m;
  m.time_boot_ms = static_cast<std::uint32_t>(time_usec / 1000);
  m.min_distance = clamp_round<std::uint16_t>(r.min_distance_m * 100);
  m.max_distance = clamp_round<std::uint16_t>(r.max_distance_m * 100);
  // out of range: report just beyond max, as real lidars do
  m.current_distance = clamp_round<std::uint16_t>((r.valid ? r.distance_m : r.max_distance_m + 0.01) * 100);
  m.type = 0;  // MAV_DISTANCE_SENSOR_LASER
  m.orientation = 25;  // MAV_SENSOR_ROTATION_PITCH_270: facing down
  m.covariance = 0;
  m.signal_quality = r.valid ? 100 : 0;
  return mavlink::pack(m, sysid_, compid_, next_seq());
}

mavlink::Frame HilPublisher::hil_optical_flow(const sim::OpticalFlowSample& f, std::uint64_t time_usec) {
  mavlink::HilOpticalFlow m;
  m.time_usec = time_usec;
  m.integration_time_us = f.integration_time_us;
  m.integrated_x = static_cast<float>(f.integrated_x_rad);
  m.integrated_y = static_cast<float>(f.integrated_y_rad);
  m.integrated_xgyro = static_cast<float>(f.integrated_xgyro_rad);
  m.integrated_ygyro = static_cast<float>(f.integrated_ygyro_rad);
  m.integrated_zgyro = static_cast<float>(f.integrated_zgyro_rad);
  m.distance = static_cast<float>(f.distance_m);
  m.quality = static_cast<std::uint8_t>(std::clamp(f.quality, 0, 255));
  return mavlink::pack(m, sysid_, compid_, next_seq());
}

mavlink::Frame HilPublisher::system_time(std::uint64_t unix_time_usec, std::uint64_t boot_time_usec) {
  mavlink::SystemTime m;
  m.time_unix_usec = unix_time_usec;
  m.time_boot_ms = static_cast<std::uint32_t>(boot_time_usec / 1000);
  return mavlink::pack(m, sysid_, compid_, next_seq());
}

}  // namespace hilsim::runtime
