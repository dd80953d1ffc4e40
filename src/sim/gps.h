#pragma once
// Simulated GPS receiver with the fields HIL_GPS carries: latitude and
// longitude (deg), altitude (m; ellipsoidal height used as MSL, see
// geodesy.h), NED velocity, ground speed, course over ground, fix type,
// eph/epv and satellites visible.
//
// Errors: position = truth + e + white, where e is a first-order
// Gauss-Markov (random-walk-like, correlation time gm_correlation_time_s)
// error per axis with stationary sigma horizontal/vertical, started from its
// stationary distribution; velocity gets white noise. The output is delayed by
// delay_samples outputs (jMAVSim: 200 ms at 20 Hz = 4; keep PX4's
// EKF2_GPS_DELAY in step with it; PX4 SITL sets 10 ms, so the default here is
// no delay). eph/epv report the modelled 1-sigma errors unless set.
//
// Cost: one GeographicLib conversion per output.
// Thread safety: none; one per vehicle.

#include <cstdint>

#include "common/time.h"
#include "math/random.h"
#include "math/types.h"
#include "geo/geodesy.h"
#include "sim/sensor_noise.h"

namespace hilsim::sim {

struct GpsConfig {
  bool enabled = true;
  double rate_hz = 10.0;
  int delay_samples = 0;
  // slowly wandering error, per axis. Small enough by default that a healthy
  // fix never differs from the barometer by PX4's 1 m home-correction
  // threshold (|e_v| > 1 m is a 3.3-sigma event), as a good receiver under
  // open sky; raise them to test an estimator against a poor one.
  double horizontal_gm_stddev_m = 0.2;
  double vertical_gm_stddev_m = 0.3;
  double gm_correlation_time_s = 60.0;
  double horizontal_noise_stddev_m = 0.05;  // white, per sample and axis
  double vertical_noise_stddev_m = 0.1;
  double horizontal_velocity_noise_stddev_m_s = 0.05;
  double vertical_velocity_noise_stddev_m_s = 0.08;
  int fix_type = 3;  // 0-1 no fix, 2 2D, 3 3D (MAVLink GPS_FIX_TYPE)
  int satellites_visible = 12;
  double reported_eph_m = 0.0;  // <= 0: sqrt(2) * horizontal sigma
  double reported_epv_m = 0.0;  // <= 0: vertical sigma
};

struct GpsSample {
  TimeNs t_ns = 0;  // when this output is emitted
  TimeNs truth_t_ns = 0;  // instant of the truth it reports (t_ns - delay)
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double alt_msl_m = 0.0;
  Vec3 v_ned_m_s = Vec3::Zero();
  double ground_speed_m_s = 0.0;
  double course_deg = 0.0;  // over ground, [0, 360), clockwise from north
  int fix_type = 0;
  double eph_m = 0.0;
  double epv_m = 0.0;
  int satellites_visible = 0;
};

class Gps {
 public:
  Gps(const GpsConfig& config, double sim_rate_hz, std::uint64_t seed);

  std::uint32_t divisor() const { return divisor_; }
  bool due(std::uint64_t step_index) const { return step_index % divisor_ == 0; }

  const GpsSample& measure(TimeNs t_ns, const Vec3& p_ned_m, const Vec3& v_ned_m_s, const geo::Geodesy& geodesy);
  const GpsSample& sample() const { return sample_; }
  // the present Gauss-Markov position error (NED, m)
  const Vec3& position_error_ned_m() const { return gm_error_ned_m_; }
  // fault injection: white position and velocity noise times `scale` (the wander unchanged)
  void set_noise_scale(double scale) { noise_scale_ = scale; }

 private:
  GpsConfig config_;
  std::uint32_t divisor_;
  Rng rng_;
  double gm_phi_ = 1.0, gm_gain_h_ = 0.0, gm_gain_v_ = 0.0;
  Vec3 gm_error_ned_m_ = Vec3::Zero();
  double eph_m_ = 0.0, epv_m_ = 0.0;
  DelayLine<GpsSample> delay_;
  GpsSample sample_;
  double noise_scale_ = 1.0;
};

}  // namespace hilsim::sim
