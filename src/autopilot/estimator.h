#pragma once
// Estimator: attitude, velocity and position of a multirotor from its
// sensors alone (IMU, magnetometer, barometer, GPS, downward rangefinder), as
// a 15-state error-state extended Kalman filter in the manner of PX4's EKF2.
//
// Nominal state: p_ned, v_ned, q_ned_body, gyro bias b_g, accel bias b_a.
// Error state (15): δp, δv, δθ (attitude error in NED: R = (I + [δθ]x) R̂),
// δb_g, δb_a. The IMU drives the prediction (strapdown: q ← q ⊗ exp((ω-b_g)dt),
// v ← v + (R (f - b_a) + g) dt); the aiding sources are fused as scalar
// updates with innovation gates:
//   GPS position (horizontal; vertical too when EKF2_HGT_REF = GPS) and
//   velocity, each against the state at the measurement's time (now minus
//   EKF2_GPS_DELAY, from a buffer of past states; every correction also
//   shifts the buffer so a delayed measurement is not counted twice);
//   barometric height, its offset learned at alignment (height 0 there);
//   magnetic heading (tilt-compensated, plus the WMM declination at the
//   origin once GPS gives the position; yaw is reset when it becomes known);
//   rangefinder height over the terrain seen at alignment, below
//   EKF2_RNG_A_HMAX (EKF2_RNG_CTRL = 1);
//   and, while no GPS aids the filter, a fake zero horizontal position (as
//   EKF2 does) to keep the velocity bounded.
// When a healthy GPS is rejected for gps_reset_timeout_s, velocity and
// horizontal position are reset to it (counted in Counters::gps_resets).
// The bias variances are bounded by scaling their rows and columns, which
// keeps the covariance positive semi-definite (clipping a diagonal entry
// alone does not).
// Alignment: the first EKF2 alignment period averages accel and mag at rest
// for roll, pitch and yaw. Local origin: the first GPS fix that passes the
// quality checks (fix 3D, eph, epv, satellites, held EKF2_REQ_GPS_H).
//
// Units: SI, times in microseconds of the sensor clock.
// Hot path: predict() and the fusions allocate nothing (fixed-size Eigen,
// a preallocated ring of past states); a GPS fusion makes one geodetic
// conversion (about a microsecond).
// Thread safety: none.

#include <array>
#include <cstdint>
#include <optional>

#include "autopilot/flight_controller.h"
#include "math/types.h"
#include "geo/geodesy.h"

namespace hilsim::autopilot {

struct EstimatorParams {
  double gyro_noise_rad_s = 0.015;  // EKF2_GYR_NOISE
  double accel_noise_m_s2 = 0.35;  // EKF2_ACC_NOISE
  double gyro_bias_noise_rad_s2 = 1e-3;  // EKF2_GYR_B_NOISE: random walk, rad/s per sqrt(s)
  double accel_bias_noise_m_s3 = 3e-3;  // EKF2_ACC_B_NOISE: random walk, m/s^2 per sqrt(s)
  double gps_pos_noise_m = 0.5;  // EKF2_GPS_P_NOISE (floor under eph)
  double gps_vel_noise_m_s = 0.1;  // EKF2_GPS_V_NOISE
  double baro_noise_m = 0.5;  // EKF2_BARO_NOISE
  double heading_noise_rad = 0.3;  // EKF2_HEAD_NOISE
  double range_noise_m = 0.1;  // EKF2_RNG_NOISE
  double gps_delay_s = 0.0;  // EKF2_GPS_DELAY
  double gps_pos_gate = 5.0;  // EKF2_GPS_P_GATE (sigma)
  double gps_vel_gate = 5.0;  // EKF2_GPS_V_GATE
  double baro_gate = 5.0;  // EKF2_BARO_GATE
  double heading_gate = 5.0;  // EKF2_HDG_GATE
  double range_gate = 5.0;  // EKF2_RNG_GATE
  double require_eph_m = 3.0;  // EKF2_REQ_EPH
  double require_epv_m = 5.0;  // EKF2_REQ_EPV
  int require_satellites = 6;  // EKF2_REQ_NSATS
  double require_gps_hold_s = 1.0;  // EKF2_REQ_GPS_H
  bool height_from_gps = false;  // EKF2_HGT_REF = 1
  bool range_aid = true;  // EKF2_RNG_CTRL = 1
  double range_aid_max_height_m = 5.0;  // EKF2_RNG_A_HMAX
  double no_aid_timeout_s = 5.0;  // EKF2_NOAID_TOUT
  // GPS velocity or position fusion failing (its innovations outside their
  // gate) this long while the GPS itself is healthy: the inertial solution
  // is what is wrong, so velocity and position are reset to the GPS and the
  // tilt and bias uncertainties reopened (EKF2 does the same after its own
  // timeout); must be below no_aid_timeout_s so the position stays valid
  double gps_reset_timeout_s = 1.5;  // EKF2_GPS_RST_T
  double align_time_s = 0.5;  // averaging at rest before the first estimate
};

class Estimator {
 public:
  static constexpr int kStates = 15;
  using Cov = Eigen::Matrix<double, kStates, kStates>;
  using Row = Eigen::Matrix<double, 1, kStates>;

  explicit Estimator(const EstimatorParams& params = {}, double magnetic_decimal_year = 2026.0);

  void set_params(const EstimatorParams& params) { params_ = params; }
  const EstimatorParams& params() const { return params_; }

  // sensor inputs
  void on_imu(const ImuInput& imu);
  void on_mag(const MagInput& mag);
  void on_baro(const BaroInput& baro);
  void on_gps(const GpsInput& gps);
  void on_range(const RangeInput& range);
  // the vehicle rests on the ground (from the landing detector): relearns the
  // terrain height the rangefinder refers to
  void set_on_ground(bool on_ground) { on_ground_ = on_ground; }

  // state
  bool aligned() const { return aligned_; }
  bool attitude_valid() const;
  bool position_valid() const;  // GPS aiding, within the no-aid timeout
  bool origin_valid() const { return geodesy_.has_value(); }
  // aligned, attitude and position variances small (for the arming check)
  bool converged() const;
  const Vec3& p_ned_m() const { return p_; }
  const Vec3& v_ned_m_s() const { return v_; }
  const Quat& q_ned_body() const { return q_; }
  const Vec3& omega_body_rad_s() const { return omega_; }  // bias-corrected gyro
  const Vec3& a_ned_m_s2() const { return a_ned_; }  // kinematic acceleration
  const Vec3& gyro_bias_rad_s() const { return bg_; }
  const Vec3& accel_bias_m_s2() const { return ba_; }
  const Cov& covariance() const { return P_; }
  double eph_m() const;
  double epv_m() const;
  double yaw_rad() const;
  double declination_rad() const { return declination_rad_; }
  // height above touchdown: rangefinder (tilt-corrected, less its reading at
  // rest on the ground) when fresh, else height above the terrain reference
  double distance_to_ground_m() const;
  bool range_fresh() const;
  std::uint64_t last_imu_us() const { return last_imu_us_; }

  // the local frame's origin (valid once origin_valid())
  const geo::Geodesy* geodesy() const { return geodesy_ ? &*geodesy_ : nullptr; }
  // geodetic position of a local point; origin_valid() must hold
  geo::GeodeticPosition geodetic_from_ned(const Vec3& p_ned_m) const;

  // the state at an earlier time from the ring of past states (the oldest or
  // newest entry when t_us is outside it)
  void past_state(std::uint64_t t_us, Vec3* p_ned_m, Quat* q_ned_body) const;

  // counters (diagnostics)
  struct Counters {
    std::uint64_t imu = 0, mag_fused = 0, baro_fused = 0, gps_fused = 0, range_fused = 0;
    std::uint64_t rejected = 0;  // innovations outside their gate
    std::uint64_t gps_resets = 0;  // velocity and position reset to the GPS after its fusion kept failing
  };
  const Counters& counters() const { return counters_; }

 private:
  struct PastState {
    std::uint64_t t_us = 0;
    Vec3 p = Vec3::Zero();
    Vec3 v = Vec3::Zero();
    Quat q = Quat::Identity();
    Vec3 correction_p = Vec3::Zero();  // the correction totals when stored
    Vec3 correction_v = Vec3::Zero();
  };
  static constexpr int kBuffer = 256;

  void align();
  void predict(const Vec3& gyro, const Vec3& accel, double dt);
  // one scalar measurement: innovation, its Jacobian and variance; returns false when gated out
  bool fuse(const Row& h, double innovation, double variance, double gate_sigma);
  void inject(const Eigen::Matrix<double, kStates, 1>& dx);
  PastState state_at(std::uint64_t t_us) const;
  void init_origin(const GpsInput& gps);
  void fuse_fake_position();
  void reset_to_gps(const GpsInput& gps, const Vec3& p_meas_ned_m, std::uint64_t t_meas_us);
  // bounds the variance of state i at max_var, scaling its row and column
  void bound_variance(int i, double max_var);

  EstimatorParams params_;
  double decimal_year_;

  // nominal state
  Vec3 p_ = Vec3::Zero(), v_ = Vec3::Zero();
  Quat q_ = Quat::Identity();
  Vec3 bg_ = Vec3::Zero(), ba_ = Vec3::Zero();
  Cov P_ = Cov::Zero();
  Vec3 omega_ = Vec3::Zero();
  Vec3 a_ned_ = Vec3::Zero();
  // totals of the corrections injected, so past states can be shifted alike
  Vec3 correction_p_ = Vec3::Zero(), correction_v_ = Vec3::Zero();
  Vec3 fake_position_ = Vec3::Zero();
  Cov work_a_, work_b_, work_c_;  // prediction scratch

  // alignment
  bool aligned_ = false;
  int align_count_ = 0;
  Vec3 align_accel_sum_ = Vec3::Zero(), align_gyro_sum_ = Vec3::Zero();
  std::uint64_t align_start_us_ = 0;
  Vec3 mag_last_ = Vec3::Zero();
  bool have_mag_ = false;
  double baro_sum_ = 0.0;
  int baro_count_ = 0;
  double baro_offset_m_ = 0.0;
  bool have_baro_offset_ = false;
  std::uint64_t aligned_since_us_ = 0;

  // timing
  std::uint64_t last_imu_us_ = 0;
  std::uint64_t last_gps_fused_us_ = 0;
  // last GPS samples whose velocity / horizontal position innovations passed their gates
  std::uint64_t last_gps_vel_accepted_us_ = 0, last_gps_pos_accepted_us_ = 0;
  std::uint64_t last_fake_us_ = 0;
  std::uint64_t gps_good_since_us_ = 0;
  bool gps_good_ = false;
  bool gps_aiding_ = false;

  // origin and declination
  std::optional<geo::Geodesy> geodesy_;
  double declination_rad_ = 0.0;

  // rangefinder
  bool on_ground_ = true;
  double terrain_z_m_ = 0.0;  // NED z of the ground under the vehicle
  double ground_clearance_m_ = 0.0;  // rangefinder height when resting on the ground
  bool terrain_valid_ = false;
  double range_distance_m_ = 0.0;
  std::uint64_t last_range_us_ = 0;
  bool range_valid_ = false;

  std::array<PastState, kBuffer> buffer_{};
  int buffer_head_ = -1;  // newest entry
  int buffer_count_ = 0;

  Counters counters_;
};

}  // namespace hilsim::autopilot
