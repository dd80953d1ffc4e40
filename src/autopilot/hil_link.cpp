#include "autopilot/hil_link.h"

#include "mavlink/hil_sensor_fields.h"

#include <algorithm>
#include <cmath>

#include "mavlink/encoder.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"

namespace hilsim::autopilot {

namespace {

constexpr std::uint32_t kAccelBits = mavlink::hil_sensor_fields::kAccel;
constexpr std::uint32_t kGyroBits = mavlink::hil_sensor_fields::kGyro;
constexpr std::uint32_t kMagBits = mavlink::hil_sensor_fields::kMag;
constexpr std::uint32_t kBaroBits = mavlink::hil_sensor_fields::kBaro;
constexpr std::uint8_t kOrientationDown = 25;  // MAV_SENSOR_ROTATION_PITCH_270

bool has(std::uint32_t fields, std::uint32_t group) { return (fields & group) == group; }

}  // namespace

const char* to_string(HilMode mode) {
  switch (mode) {
    case HilMode::kLockstep:
      return "lockstep";
    case HilMode::kBoardDriven:
      return "board-driven";
    case HilMode::kHitl:
      return "hitl";
  }
  return "?";
}

HilLink::HilLink(FlightController& controller, const HilLinkConfig& config) : fc_(controller), config_(config) {}

void HilLink::on_connect(LinkOutbox& out) const {
  mavlink::Heartbeat hb;
  hb.type = config_.mav_type;
  hb.autopilot = mavlink::MAV_AUTOPILOT_PX4;
  const bool armed = fc_.status().armed;
  hb.base_mode = static_cast<std::uint8_t>(mavlink::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED |
                                           (armed ? mavlink::MAV_MODE_FLAG_SAFETY_ARMED : 0) |
                                           (config_.mode == HilMode::kHitl ? mavlink::MAV_MODE_FLAG_HIL_ENABLED : 0));
  hb.system_status = armed ? mavlink::MAV_STATE_ACTIVE : mavlink::MAV_STATE_STANDBY;
  out.send(hb);
  if (config_.mode == HilMode::kHitl) return;  // never ask for ground truth on a real board
  mavlink::CommandLong c;
  c.target_system = 0;
  c.target_component = 0;
  c.command = mavlink::MAV_CMD_SET_MESSAGE_INTERVAL;
  c.param1 = static_cast<float>(mavlink::HilStateQuaternion::kId);
  c.param2 = static_cast<float>(config_.ground_truth_interval_us);
  out.send(c);
}

HilLink::Consumed HilLink::consume(const mavlink::Frame& frame, std::uint64_t stamp_us) {
  Consumed r;
  const bool lockstep = config_.mode == HilMode::kLockstep;
  switch (frame.msgid) {
    case mavlink::HilSensor::kId: {
      r.hil = true;
      ++counters_.hil_sensor;
      mavlink::HilSensor m;
      mavlink::unpack(frame, m);
      if (m.id != config_.sensor_instance) {
        ++counters_.other_instance;
        return r;
      }
      if (lockstep) {
        if (have_sensor_ && m.time_usec < sim_time_us_) ++counters_.time_regressions;
        sim_time_us_ = m.time_usec;
        have_sensor_ = true;
      }
      const std::uint64_t t = lockstep ? m.time_usec : stamp_us;
      // slower sensors first, so the control cycle after the IMU sees them
      if (has(m.fields_updated, kMagBits)) {
        fc_.on_mag(MagInput{t, Vec3(m.xmag, m.ymag, m.zmag)});
        ++counters_.mag;
      }
      if (has(m.fields_updated, kBaroBits)) {
        fc_.on_baro(BaroInput{t, m.abs_pressure, m.temperature, m.pressure_alt});
        ++counters_.baro;
      }
      if (has(m.fields_updated, kAccelBits) && has(m.fields_updated, kGyroBits)) {
        fc_.on_imu(ImuInput{t, Vec3(m.xacc, m.yacc, m.zacc), Vec3(m.xgyro, m.ygyro, m.zgyro)});
        ++counters_.imu;
        r.imu = true;
      }
      r.sensor_time_us = t;
      return r;
    }
    case mavlink::HilGps::kId: {
      r.hil = true;
      mavlink::HilGps m;
      mavlink::unpack(frame, m);
      if (m.id != config_.sensor_instance) {
        ++counters_.other_instance;
        return r;
      }
      GpsInput g;
      g.t_us = lockstep ? sim_time_us_ : stamp_us;
      g.fix_type = m.fix_type;
      g.lat_deg = m.lat * 1e-7;
      g.lon_deg = m.lon * 1e-7;
      g.alt_msl_m = m.alt * 1e-3;
      g.v_ned_m_s = Vec3(m.vn * 0.01, m.ve * 0.01, m.vd * 0.01);
      // eph / epv: cm as PX4 reads them; 65535 (unknown) reads as 655 m, i.e. useless
      g.eph_m = m.eph * 0.01;
      g.epv_m = m.epv * 0.01;
      g.satellites = m.satellites_visible == 255 ? 0 : m.satellites_visible;
      gps_ = g;
      have_gps_ = true;
      fc_.on_gps(g);
      ++counters_.gps;
      r.sensor_time_us = g.t_us;
      return r;
    }
    case mavlink::DistanceSensor::kId: {
      r.hil = true;
      mavlink::DistanceSensor m;
      mavlink::unpack(frame, m);
      if (m.orientation != kOrientationDown) return r;
      RangeInput in;
      in.t_us = lockstep ? sim_time_us_ : stamp_us;
      in.distance_m = m.current_distance * 0.01;
      in.valid = m.current_distance >= m.min_distance && (m.max_distance == 0 || m.current_distance <= m.max_distance);
      fc_.on_range(in);
      ++counters_.range;
      r.sensor_time_us = in.t_us;
      return r;
    }
    case mavlink::HilOpticalFlow::kId:
      r.hil = true;
      ++counters_.flow;
      return r;
    case mavlink::HilStateQuaternion::kId:
      r.hil = true;
      ++counters_.ground_truth;
      return r;
    default:
      return r;
  }
}

void HilLink::send_actuators(std::uint64_t time_usec, const std::array<double, 16>& outputs, LinkOutbox& out) {
  mavlink::HilActuatorControls m;
  m.time_usec = time_usec;
  const int n = std::clamp(fc_.motor_count(), 0, 16);
  for (int i = 0; i < n; ++i) {
    const double u = outputs[static_cast<std::size_t>(i)];
    m.controls[static_cast<std::size_t>(i)] = std::isfinite(u) ? static_cast<float>(std::clamp(u, 0.0, 1.0)) : 0.0f;
  }
  const bool armed = fc_.status().armed;
  m.mode = static_cast<std::uint8_t>(mavlink::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED |
                                     (armed ? mavlink::MAV_MODE_FLAG_SAFETY_ARMED : 0));
  m.flags = config_.mode == HilMode::kLockstep ? mavlink::HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP : 0;
  out.send(m);
  ++counters_.actuators_sent;
}

HilLink::Consumed HilLink::step(const mavlink::Frame& frame, std::uint64_t stamp_us, LinkOutbox& out) {
  const Consumed r = consume(frame, stamp_us);
  if (r.imu) send_actuators(r.sensor_time_us, fc_.update(r.sensor_time_us), out);
  return r;
}

}  // namespace hilsim::autopilot
