#include "autopilot/estimator.h"

#include <algorithm>
#include <cmath>

#include "math/rotation.h"
#include "geo/magnetic_field.h"

namespace hilsim::autopilot {

namespace {

// state blocks of the error state
constexpr int kP = 0, kV = 3, kTh = 6, kBg = 9, kBa = 12;
const Vec3 kGravityNed(0.0, 0.0, kStandardGravity);

double us_to_s(std::int64_t dt_us) { return static_cast<double>(dt_us) * 1e-6; }

// yaw of an attitude (3-2-1 Euler), from the rotation matrix
double yaw_of(const Mat3& r) { return std::atan2(r(1, 0), r(0, 0)); }

// tilt-compensated magnetic heading (before declination) of a body-frame field
bool mag_heading(const Mat3& r_ned_body, const Vec3& field_frd, double* heading_rad) {
  // rotate the field with the attitude, then take out the yaw: the field in a
  // level frame along the true heading, whatever the estimated yaw
  const double yaw = yaw_of(r_ned_body);
  const Vec3 m_ned = r_ned_body * field_frd;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double mx = c * m_ned.x() + s * m_ned.y();
  const double my = -s * m_ned.x() + c * m_ned.y();
  if (std::hypot(mx, my) < 0.02) return false;
  // mx = H cos(psi - D), my = -H sin(psi - D)
  *heading_rad = std::atan2(-my, mx);
  return true;
}

}  // namespace

Estimator::Estimator(const EstimatorParams& params, double magnetic_decimal_year)
    : params_(params), decimal_year_(magnetic_decimal_year) {}

bool Estimator::attitude_valid() const {
  if (!aligned_) return false;
  const double tilt_var = std::max(P_(kTh, kTh), P_(kTh + 1, kTh + 1));
  return tilt_var < std::pow(10.0 * kDegToRad, 2);
}

bool Estimator::position_valid() const {
  if (!aligned_ || !gps_aiding_ || !geodesy_) return false;
  if (last_imu_us_ > last_gps_fused_us_ &&
      us_to_s(static_cast<std::int64_t>(last_imu_us_ - last_gps_fused_us_)) > params_.no_aid_timeout_s) {
    return false;
  }
  return eph_m() < 5.0 * std::max(params_.require_eph_m, 1.0);
}

bool Estimator::converged() const {
  if (!aligned_ || !position_valid()) return false;
  if (us_to_s(static_cast<std::int64_t>(last_imu_us_ - aligned_since_us_)) < 1.0) return false;
  const double tilt_var = std::max(P_(kTh, kTh), P_(kTh + 1, kTh + 1));
  const double yaw_var = P_(kTh + 2, kTh + 2);
  return tilt_var < std::pow(3.0 * kDegToRad, 2) && yaw_var < std::pow(10.0 * kDegToRad, 2) &&
         eph_m() < params_.require_eph_m && epv_m() < params_.require_epv_m;
}

double Estimator::eph_m() const { return std::sqrt(std::max(P_(kP, kP) + P_(kP + 1, kP + 1), 0.0)); }
double Estimator::epv_m() const { return std::sqrt(std::max(P_(kP + 2, kP + 2), 0.0)); }
double Estimator::yaw_rad() const { return yaw_of(q_.toRotationMatrix()); }

bool Estimator::range_fresh() const {
  return range_valid_ && last_imu_us_ >= last_range_us_ &&
         us_to_s(static_cast<std::int64_t>(last_imu_us_ - last_range_us_)) < 0.2;
}

double Estimator::distance_to_ground_m() const {
  if (range_fresh()) {
    const double cos_tilt = q_.toRotationMatrix()(2, 2);
    if (cos_tilt > 0.5) return range_distance_m_ * cos_tilt - ground_clearance_m_;
  }
  if (terrain_valid_) return terrain_z_m_ - p_.z() - ground_clearance_m_;
  return -p_.z();
}

geo::GeodeticPosition Estimator::geodetic_from_ned(const Vec3& p_ned_m) const {
  return geodesy_ ? geodesy_->geodetic_from_ned(p_ned_m) : geo::GeodeticPosition{};
}

// ---- IMU: alignment and prediction ----

void Estimator::on_imu(const ImuInput& imu) {
  ++counters_.imu;
  if (!imu.accel_frd_m_s2.allFinite() || !imu.gyro_frd_rad_s.allFinite()) return;
  const bool first = last_imu_us_ == 0;
  const double dt = first ? 0.0 : us_to_s(static_cast<std::int64_t>(imu.t_us - last_imu_us_));
  last_imu_us_ = imu.t_us;

  if (!aligned_) {
    if (align_count_ == 0) align_start_us_ = imu.t_us;
    align_accel_sum_ += imu.accel_frd_m_s2;
    align_gyro_sum_ += imu.gyro_frd_rad_s;
    ++align_count_;
    const double elapsed = us_to_s(static_cast<std::int64_t>(imu.t_us - align_start_us_));
    if (elapsed >= params_.align_time_s && align_count_ >= 10 && have_mag_ && baro_count_ > 0) align();
    return;
  }
  if (first || dt <= 0.0 || dt > 0.1) return;  // a gap: hold the state, wait for the next sample
  predict(imu.gyro_frd_rad_s, imu.accel_frd_m_s2, dt);

  // remember the state for delayed measurements
  buffer_head_ = (buffer_head_ + 1) % kBuffer;
  buffer_count_ = std::min(buffer_count_ + 1, kBuffer);
  PastState& s = buffer_[static_cast<std::size_t>(buffer_head_)];
  s.t_us = imu.t_us;
  s.p = p_;
  s.v = v_;
  s.q = q_;
  s.correction_p = correction_p_;
  s.correction_v = correction_v_;

  // no GPS: a fake position keeps the horizontal velocity bounded
  if (!gps_aiding_ && us_to_s(static_cast<std::int64_t>(imu.t_us - last_fake_us_)) >= 0.2) {
    last_fake_us_ = imu.t_us;
    fuse_fake_position();
  }
}

void Estimator::align() {
  const Vec3 f = align_accel_sum_ / align_count_;
  // the specific force at rest points up (-z in NED): roll and pitch from it
  const double roll = std::atan2(-f.y(), -f.z());
  const double pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  Quat q_tilt = quat_from_euler({roll, pitch, 0.0});
  double heading = 0.0;
  mag_heading(q_tilt.toRotationMatrix(), mag_last_, &heading);
  q_ = quat_from_euler({roll, pitch, wrap_pi(heading + declination_rad_)});
  bg_ = align_gyro_sum_ / align_count_;
  // at rest the mean gyro is the bias, but only trust it when small
  if (bg_.norm() > 0.05) bg_.setZero();
  ba_.setZero();
  p_.setZero();
  v_.setZero();
  baro_offset_m_ = baro_sum_ / baro_count_;
  have_baro_offset_ = true;

  P_.setZero();
  P_.block<3, 3>(kP, kP).diagonal().setConstant(0.5 * 0.5);
  P_.block<3, 3>(kV, kV).diagonal().setConstant(0.3 * 0.3);
  P_.block<3, 3>(kTh, kTh).diagonal() =
      Vec3(std::pow(2.0 * kDegToRad, 2), std::pow(2.0 * kDegToRad, 2), std::pow(10.0 * kDegToRad, 2));
  P_.block<3, 3>(kBg, kBg).diagonal().setConstant(std::pow(0.2 * kDegToRad, 2));
  P_.block<3, 3>(kBa, kBa).diagonal().setConstant(0.05 * 0.05);
  aligned_ = true;
  aligned_since_us_ = last_imu_us_;
  last_fake_us_ = last_imu_us_;
}

void Estimator::predict(const Vec3& gyro, const Vec3& accel, double dt) {
  const Vec3 w = gyro - bg_;
  const Vec3 f = accel - ba_;
  omega_ = w;
  const Mat3 r = q_.toRotationMatrix();
  const Vec3 f_ned = r * f;
  a_ned_ = f_ned + kGravityNed;

  // nominal state: strapdown with the rotation at the start of the interval
  q_ = (q_ * quat_exp_body(w, dt)).normalized();
  p_ += v_ * dt + 0.5 * a_ned_ * dt * dt;
  v_ += a_ned_ * dt;

  // covariance: Phi = I + A with A's nonzero blocks p<-v, v<-theta, v<-b_a, theta<-b_g
  const Mat3 a_v_th = -skew(f_ned) * dt;
  const Mat3 a_v_ba = -r * dt;
  const Mat3 a_th_bg = -r * dt;
  auto apply_a = [&](const Cov& x, Cov& out) {
    out.setZero();
    out.block<3, kStates>(kP, 0) = dt * x.block<3, kStates>(kV, 0);
    out.block<3, kStates>(kV, 0).noalias() = a_v_th * x.block<3, kStates>(kTh, 0);
    out.block<3, kStates>(kV, 0).noalias() += a_v_ba * x.block<3, kStates>(kBa, 0);
    out.block<3, kStates>(kTh, 0).noalias() = a_th_bg * x.block<3, kStates>(kBg, 0);
  };
  apply_a(P_, work_a_);  // A P
  work_b_ = work_a_.transpose();  // P A'
  apply_a(work_b_, work_c_);  // A P A'
  P_ += work_a_ + work_b_ + work_c_;

  // process noise, per step as EKF2 takes it
  const double q_v = std::pow(params_.accel_noise_m_s2 * dt, 2);
  const double q_th = std::pow(params_.gyro_noise_rad_s * dt, 2);
  // biases: random walks in continuous time (variance grows with dt)
  const double q_bg = params_.gyro_bias_noise_rad_s2 * params_.gyro_bias_noise_rad_s2 * dt;
  const double q_ba = params_.accel_bias_noise_m_s3 * params_.accel_bias_noise_m_s3 * dt;
  for (int i = 0; i < 3; ++i) {
    P_(kV + i, kV + i) += q_v;
    P_(kTh + i, kTh + i) += q_th;
    P_(kBg + i, kBg + i) += q_bg;
    P_(kBa + i, kBa + i) += q_ba;
  }
  // keep the bias variances bounded (they are only weakly observable at hover)
  for (int i = 0; i < 3; ++i) {
    bound_variance(kBg + i, std::pow(2.0 * kDegToRad, 2));
    bound_variance(kBa + i, 0.5 * 0.5);
  }
}

void Estimator::bound_variance(int i, double max_var) {
  const double var = P_(i, i);
  if (!(var > max_var)) return;
  // P' = S P S with S = I except S_ii = sqrt(max / var): still a covariance
  const double scale = std::sqrt(max_var / var);
  P_.row(i) *= scale;
  P_.col(i) *= scale;
}

// ---- fusion ----

bool Estimator::fuse(const Row& h, double innovation, double variance, double gate_sigma) {
  const Eigen::Matrix<double, kStates, 1> pht = P_ * h.transpose();
  const double s = h.dot(pht) + variance;
  if (!(s > 0.0) || !std::isfinite(innovation)) return false;
  if (innovation * innovation > gate_sigma * gate_sigma * s) {
    ++counters_.rejected;
    return false;
  }
  const Eigen::Matrix<double, kStates, 1> k = pht / s;
  P_.noalias() -= k * pht.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  for (int i = 0; i < kStates; ++i) P_(i, i) = std::max(P_(i, i), 1e-12);
  inject(k * innovation);
  return true;
}

void Estimator::inject(const Eigen::Matrix<double, kStates, 1>& dx) {
  const Vec3 dp = dx.segment<3>(kP), dv = dx.segment<3>(kV), dth = dx.segment<3>(kTh);
  p_ += dp;
  v_ += dv;
  correction_p_ += dp;
  correction_v_ += dv;
  const double angle = dth.norm();
  if (angle > 1e-12) q_ = (Quat(Eigen::AngleAxisd(angle, dth / angle)) * q_).normalized();
  bg_ += dx.segment<3>(kBg);
  ba_ += dx.segment<3>(kBa);
  bg_ = bg_.cwiseMax(-0.2).cwiseMin(0.2);
  ba_ = ba_.cwiseMax(-2.0).cwiseMin(2.0);
}

Estimator::PastState Estimator::state_at(std::uint64_t t_us) const {
  PastState s;
  if (buffer_count_ == 0) {
    s.t_us = last_imu_us_;
    s.p = p_;
    s.v = v_;
    s.q = q_;
    return s;
  }
  int index = buffer_head_;
  for (int n = 1; n < buffer_count_; ++n) {
    if (buffer_[static_cast<std::size_t>(index)].t_us <= t_us) break;
    index = (index + kBuffer - 1) % kBuffer;
  }
  s = buffer_[static_cast<std::size_t>(index)];
  // corrections made since this entry was stored shift it as they shifted the present state
  s.p += correction_p_ - s.correction_p;
  s.v += correction_v_ - s.correction_v;
  return s;
}

void Estimator::past_state(std::uint64_t t_us, Vec3* p_ned_m, Quat* q_ned_body) const {
  const PastState s = state_at(t_us);
  if (p_ned_m) *p_ned_m = s.p;
  if (q_ned_body) *q_ned_body = s.q;
}

void Estimator::fuse_fake_position() {
  // on the ground the vehicle does not move; in the air allow a wide error
  const double sigma = on_ground_ ? 0.5 : 10.0;
  for (int i = 0; i < 2; ++i) {
    Row h = Row::Zero();
    h(kP + i) = 1.0;
    fuse(h, fake_position_(i) - p_(i), sigma * sigma, 1e6);
  }
}

void Estimator::on_mag(const MagInput& mag) {
  if (!mag.field_frd_gauss.allFinite()) return;
  mag_last_ = mag.field_frd_gauss;
  have_mag_ = true;
  if (!aligned_) return;
  const Mat3 r = q_.toRotationMatrix();
  if (r(2, 2) < 0.5) return;  // too tilted for a heading
  double heading = 0.0;
  if (!mag_heading(r, mag.field_frd_gauss, &heading)) return;
  const double innovation = wrap_pi(heading + declination_rad_ - yaw_of(r));
  // d yaw / d theta (NED attitude error) for yaw = atan2(R10, R00)
  const double den = r(0, 0) * r(0, 0) + r(1, 0) * r(1, 0);
  if (den < 1e-6) return;
  Row h = Row::Zero();
  h(kTh) = -r(0, 0) * r(2, 0) / den;
  h(kTh + 1) = -r(1, 0) * r(2, 0) / den;
  h(kTh + 2) = 1.0;
  if (fuse(h, innovation, params_.heading_noise_rad * params_.heading_noise_rad, params_.heading_gate)) {
    ++counters_.mag_fused;
  }
}

void Estimator::on_baro(const BaroInput& baro) {
  if (!std::isfinite(baro.pressure_alt_m)) return;
  if (!aligned_) {
    baro_sum_ += baro.pressure_alt_m;
    ++baro_count_;
    return;
  }
  const double z_meas = -(baro.pressure_alt_m - baro_offset_m_);
  Row h = Row::Zero();
  h(kP + 2) = 1.0;
  const double var = params_.baro_noise_m * params_.baro_noise_m;
  if (fuse(h, z_meas - p_.z(), var, params_.baro_gate)) ++counters_.baro_fused;
}

void Estimator::init_origin(const GpsInput& gps) {
  geodesy_.emplace(geo::GeodeticPosition{gps.lat_deg, gps.lon_deg, gps.alt_msl_m + p_.z()});
  // the position is where the GPS says: local (0, 0, z)
  p_.x() = 0.0;
  p_.y() = 0.0;
  v_.x() = gps.v_ned_m_s.x();
  v_.y() = gps.v_ned_m_s.y();
  const double pos_var = std::pow(std::max(gps.eph_m, params_.gps_pos_noise_m), 2);
  for (int i = 0; i < 2; ++i) {
    P_.row(kP + i).setZero();
    P_.col(kP + i).setZero();
    P_(kP + i, kP + i) = pos_var;
    P_.row(kV + i).setZero();
    P_.col(kV + i).setZero();
    P_(kV + i, kV + i) = params_.gps_vel_noise_m_s * params_.gps_vel_noise_m_s;
  }
  // magnetic declination at the origin, then turn the heading by the change
  const geo::WorldMagneticModel wmm = geo::WorldMagneticModel::builtin();
  const Vec3 field = wmm.field_ned_gauss(gps.lat_deg, gps.lon_deg, gps.alt_msl_m, decimal_year_);
  const double declination = std::atan2(field.y(), field.x());
  q_ = (Quat(Eigen::AngleAxisd(declination - declination_rad_, Vec3::UnitZ())) * q_).normalized();
  declination_rad_ = declination;
  // past states are in the old frame: start the buffer again
  buffer_count_ = 0;
  buffer_head_ = -1;
  gps_aiding_ = true;
  last_gps_fused_us_ = gps.t_us;
  last_gps_vel_accepted_us_ = last_gps_pos_accepted_us_ = gps.t_us;
}

void Estimator::on_gps(const GpsInput& gps) {
  const bool quality = gps.fix_type >= 3 && gps.eph_m <= params_.require_eph_m && gps.epv_m <= params_.require_epv_m &&
                       gps.satellites >= params_.require_satellites && std::isfinite(gps.lat_deg) &&
                       std::isfinite(gps.lon_deg) && std::isfinite(gps.alt_msl_m) && gps.v_ned_m_s.allFinite();
  if (!quality) {
    gps_good_ = false;
    return;
  }
  if (!gps_good_) {
    gps_good_ = true;
    gps_good_since_us_ = gps.t_us;
  }
  if (!aligned_) return;
  if (!geodesy_) {
    if (us_to_s(static_cast<std::int64_t>(gps.t_us - gps_good_since_us_)) >= params_.require_gps_hold_s) {
      init_origin(gps);
    }
    return;
  }

  const Vec3 p_meas = geodesy_->ned_from_geodetic({gps.lat_deg, gps.lon_deg, gps.alt_msl_m});
  const std::uint64_t delay_us = static_cast<std::uint64_t>(std::max(params_.gps_delay_s, 0.0) * 1e6);
  const std::uint64_t t_meas = gps.t_us > delay_us ? gps.t_us - delay_us : 0;

  // back from an outage: start again from the GPS position
  if (!position_valid()) {
    const PastState s = state_at(t_meas);
    const Vec3 dp = p_meas - s.p;
    const Vec3 dv = gps.v_ned_m_s - s.v;
    for (int i = 0; i < 2; ++i) {
      p_(i) += dp(i);
      v_(i) += dv(i);
      correction_p_(i) += dp(i);
      correction_v_(i) += dv(i);
      P_.row(kP + i).setZero();
      P_.col(kP + i).setZero();
      P_(kP + i, kP + i) = std::pow(std::max(gps.eph_m, params_.gps_pos_noise_m), 2);
    }
    gps_aiding_ = true;
    last_gps_fused_us_ = gps.t_us;
    last_gps_vel_accepted_us_ = last_gps_pos_accepted_us_ = gps.t_us;
    return;
  }

  bool fused = false;
  // the inertial solution has drifted away from a healthy GPS: start again from it
  const std::uint64_t accepted_us = std::min(last_gps_vel_accepted_us_, last_gps_pos_accepted_us_);
  if (accepted_us != 0 && gps.t_us > accepted_us &&
      us_to_s(static_cast<std::int64_t>(gps.t_us - accepted_us)) > params_.gps_reset_timeout_s) {
    reset_to_gps(gps, p_meas, t_meas);
    return;
  }
  const double pos_var_h = std::pow(std::max(gps.eph_m, params_.gps_pos_noise_m), 2);
  const double pos_var_v = std::pow(std::max(gps.epv_m, 1.5 * params_.gps_pos_noise_m), 2);
  const double vel_var = params_.gps_vel_noise_m_s * params_.gps_vel_noise_m_s;
  // each vector is gated as a whole (EKF2's test ratios): one axis outside its
  // gate rejects the others too, so a jump on one axis cannot hide behind a
  // quiet one
  const PastState at_meas = state_at(t_meas);
  auto gate_all = [&](int first, int n, const Vec3& innovation, const Vec3& var, double gate) {
    for (int i = 0; i < n; ++i) {
      const double s_i = P_(first + i, first + i) + var(i);
      if (!(innovation(i) * innovation(i) <= gate * gate * s_i)) {
        ++counters_.rejected;
        return false;
      }
    }
    return true;
  };
  const Vec3 vel_innovation = gps.v_ned_m_s - at_meas.v;
  const Vec3 pos_innovation = p_meas - at_meas.p;
  const int axes = params_.height_from_gps ? 3 : 2;
  const bool vel_fused = gate_all(kV, 3, vel_innovation, Vec3::Constant(vel_var), params_.gps_vel_gate);
  const bool pos_fused =
      gate_all(kP, axes, pos_innovation, Vec3(pos_var_h, pos_var_h, pos_var_v), params_.gps_pos_gate);
  constexpr double kGated = 1e6;  // already gated above
  if (vel_fused) {
    for (int i = 0; i < 3; ++i) {
      Row h = Row::Zero();
      h(kV + i) = 1.0;
      fuse(h, gps.v_ned_m_s(i) - state_at(t_meas).v(i), vel_var, kGated);
    }
  }
  if (pos_fused) {
    for (int i = 0; i < axes; ++i) {
      Row h = Row::Zero();
      h(kP + i) = 1.0;
      fuse(h, p_meas(i) - state_at(t_meas).p(i), i < 2 ? pos_var_h : pos_var_v, kGated);
    }
  }
  if (vel_fused) last_gps_vel_accepted_us_ = gps.t_us;
  if (pos_fused) last_gps_pos_accepted_us_ = gps.t_us;
  fused = vel_fused || pos_fused;
  if (fused) {
    ++counters_.gps_fused;
    last_gps_fused_us_ = gps.t_us;
    fake_position_ = p_;
  }
}

void Estimator::reset_to_gps(const GpsInput& gps, const Vec3& p_meas, std::uint64_t t_meas) {
  ++counters_.gps_resets;
  const PastState s = state_at(t_meas);
  const Vec3 dv = gps.v_ned_m_s - s.v;
  const int axes = params_.height_from_gps ? 3 : 2;
  for (int i = 0; i < 3; ++i) {
    v_(i) += dv(i);
    correction_v_(i) += dv(i);
    if (i < axes) {
      const double dp = p_meas(i) - s.p(i);
      p_(i) += dp;
      correction_p_(i) += dp;
    }
  }
  // velocity and position from the GPS, uncorrelated with the rest; tilt and
  // biases reopened so the next fusions can correct what led here
  auto reset_block = [&](int first, int n, double var) {
    for (int i = first; i < first + n; ++i) {
      P_.row(i).setZero();
      P_.col(i).setZero();
      P_(i, i) = var;
    }
  };
  reset_block(kV, 3, std::pow(std::max(params_.gps_vel_noise_m_s, 0.3), 2));
  reset_block(kP, axes, std::pow(std::max(gps.eph_m, params_.gps_pos_noise_m), 2));
  for (int i = 0; i < 2; ++i) P_(kTh + i, kTh + i) = std::max(P_(kTh + i, kTh + i), std::pow(5.0 * kDegToRad, 2));
  for (int i = 0; i < 3; ++i) {
    P_(kBg + i, kBg + i) = std::max(P_(kBg + i, kBg + i), std::pow(1.0 * kDegToRad, 2));
    P_(kBa + i, kBa + i) = std::max(P_(kBa + i, kBa + i), 0.1 * 0.1);
  }
  last_gps_fused_us_ = gps.t_us;
  last_gps_vel_accepted_us_ = last_gps_pos_accepted_us_ = gps.t_us;
  fake_position_ = p_;
}

void Estimator::on_range(const RangeInput& range) {
  range_valid_ = range.valid && std::isfinite(range.distance_m) && range.distance_m > 0.0;
  if (!range_valid_) return;
  range_distance_m_ = range.distance_m;
  last_range_us_ = range.t_us;
  if (!aligned_) return;
  const double cos_tilt = q_.toRotationMatrix()(2, 2);
  if (cos_tilt < std::cos(30.0 * kDegToRad)) return;
  const double height = range.distance_m * cos_tilt;
  if (on_ground_) {
    // learn the ground under the vehicle and the sensor's height over it at
    // rest; no fusion while it rests on the ground
    terrain_z_m_ = terrain_valid_ ? 0.9 * terrain_z_m_ + 0.1 * (p_.z() + height) : p_.z() + height;
    ground_clearance_m_ = terrain_valid_ ? 0.9 * ground_clearance_m_ + 0.1 * height : height;
    terrain_valid_ = true;
    return;
  }
  if (!params_.range_aid || !terrain_valid_ || height > params_.range_aid_max_height_m) return;
  Row h = Row::Zero();
  h(kP + 2) = 1.0;
  const double var = params_.range_noise_m * params_.range_noise_m;
  if (fuse(h, (terrain_z_m_ - height) - p_.z(), var, params_.range_gate)) ++counters_.range_fused;
}

}  // namespace hilsim::autopilot
