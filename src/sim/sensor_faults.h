#pragma once
// SensorFaults: what a failing sensor does to the outputs a SensorSuite
// reports (fault injection; runtime/fault_schedule.h turns a scenario's
// `faults:` list into these). All off by default. Applied inside
// SensorSuite::update on the truth or on the finished sample, so a fault goes
// through the same rates, delays and noise as a healthy reading:
//
//   gps_offset_ned_m     a position jump: the receiver reports truth + offset
//   gps_jamming          no fix: fix type 1, 2 satellites, eph/epv 100 m,
//                        position and velocity noise x100 (messages still come)
//   baro_stuck           the pressure sensor repeats its last reading
//   baro_drift_m_s       the pressure altitude walks away from the truth at
//                        this rate from the moment it is set (a leaking port)
//   mag_stuck            the magnetometer repeats its last reading
//   accel/gyro bias      a step in the IMU biases, body FRD
//   range_dropout        the rangefinder reports no return (valid = false)
//   flow_dropout         the optical flow reports quality 0
//
// Thread safety: plain data.

#include "common/time.h"
#include "math/types.h"

namespace hilsim::sim {

struct SensorFaults {
  Vec3 gps_offset_ned_m = Vec3::Zero();
  bool gps_jamming = false;
  bool baro_stuck = false;
  double baro_drift_m_s = 0.0;
  bool mag_stuck = false;
  Vec3 accel_bias_frd_m_s2 = Vec3::Zero();
  Vec3 gyro_bias_frd_rad_s = Vec3::Zero();
  bool range_dropout = false;
  bool flow_dropout = false;

  bool any() const {
    return !gps_offset_ned_m.isZero(0) || gps_jamming || baro_stuck || baro_drift_m_s != 0.0 || mag_stuck ||
           !accel_bias_frd_m_s2.isZero(0) || !gyro_bias_frd_rad_s.isZero(0) || range_dropout || flow_dropout;
  }
};

}  // namespace hilsim::sim
