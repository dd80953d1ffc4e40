#include "autopilot/position_control.h"

#include <algorithm>

namespace hilsim::autopilot {

Quat attitude_from_body_z(const Vec3& body_z_in, double yaw) {
  const Vec3 body_z = body_z_in.normalized();
  const Vec3 y_c(-std::sin(yaw), std::cos(yaw), 0.0);
  Vec3 body_x = y_c.cross(body_z);
  if (body_x.norm() < 1e-6) body_x = Vec3(std::cos(yaw), std::sin(yaw), 0.0);  // thrust axis horizontal
  body_x.normalize();
  const Vec3 body_y = body_z.cross(body_x);
  Mat3 r;
  r.col(0) = body_x;
  r.col(1) = body_y;
  r.col(2) = body_z;
  return Quat(r).normalized();
}

PositionControlOutput PositionControl::update(const PositionSetpoint& sp, const Vec3& p, const Vec3& v, const Vec3& a,
                                              double dt, bool integrate) {
  PositionControlOutput out;

  // position P -> velocity setpoint, with the feed-forward
  Vec3 v_sp = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(sp.v_ned_m_s(i))) v_sp(i) = sp.v_ned_m_s(i);
  }
  const bool pos_xy = std::isfinite(sp.p_ned_m.x()) && std::isfinite(sp.p_ned_m.y());
  if (pos_xy) {
    const Vec3 e(sp.p_ned_m.x() - p.x(), sp.p_ned_m.y() - p.y(), 0.0);
    Vec3 v_p = params_.xy_p * e;
    // braking bound: from the error's distance, stop with half the horizontal acceleration
    const double d = e.norm();
    const double v_brake = std::sqrt(params_.acc_hor_m_s2 * d);
    if (v_p.norm() > v_brake) v_p *= v_brake / v_p.norm();
    v_sp += v_p;
  } else {
    for (int i = 0; i < 2; ++i) {
      if (std::isfinite(sp.p_ned_m(i))) v_sp(i) += params_.xy_p * (sp.p_ned_m(i) - p(i));
    }
  }
  if (std::isfinite(sp.p_ned_m.z())) {
    const double e = sp.p_ned_m.z() - p.z();
    double v_p = params_.z_p * e;
    const double acc = e > 0.0 ? params_.acc_down_m_s2 : params_.acc_up_m_s2;
    const double v_brake = std::sqrt(acc * std::abs(e));
    v_p = std::clamp(v_p, -v_brake, v_brake);
    v_sp.z() += v_p;
  }

  // speed limits
  const double v_xy = std::hypot(v_sp.x(), v_sp.y());
  const double v_xy_max = std::max(sp.speed_xy_max_m_s, 0.0);
  if (v_xy > v_xy_max && v_xy > 0.0) {
    v_sp.x() *= v_xy_max / v_xy;
    v_sp.y() *= v_xy_max / v_xy;
  }
  v_sp.z() = std::clamp(v_sp.z(), -std::max(sp.speed_up_max_m_s, 0.0), std::max(sp.speed_down_max_m_s, 0.0));

  // acceleration limits on the velocity setpoint
  if (dt > 0.0) {
    Vec3 dv = v_sp - v_sp_prev_;
    const double dxy = std::hypot(dv.x(), dv.y());
    const double max_xy = params_.acc_hor_m_s2 * dt;
    if (dxy > max_xy) {
      dv.x() *= max_xy / dxy;
      dv.y() *= max_xy / dxy;
    }
    // speeding up upwards or braking a descent use the up limit
    dv.z() = std::clamp(dv.z(), -params_.acc_up_m_s2 * dt, params_.acc_down_m_s2 * dt);
    v_sp = v_sp_prev_ + dv;
  }
  v_sp_prev_ = v_sp;
  out.v_sp_ned_m_s = v_sp;

  // velocity PID -> acceleration
  const Vec3 v_err = v_sp - v;
  Vec3 acc_sp;
  acc_sp.x() = params_.xy_vel_p * v_err.x() + integral_.x() - params_.xy_vel_d * a.x() + sp.a_ned_m_s2.x();
  acc_sp.y() = params_.xy_vel_p * v_err.y() + integral_.y() - params_.xy_vel_d * a.y() + sp.a_ned_m_s2.y();
  acc_sp.z() = params_.z_vel_p * v_err.z() + integral_.z() - params_.z_vel_d * a.z() + sp.a_ned_m_s2.z();

  // thrust direction, with standard gravity for the tilt; tilt limit
  const double tilt_max = std::isfinite(sp.tilt_max_rad) ? sp.tilt_max_rad : params_.tilt_max_rad;
  Vec3 body_z(-acc_sp.x(), -acc_sp.y(), kStandardGravity);
  body_z.normalize();
  const double cos_max = std::cos(std::clamp(tilt_max, 0.0, 89.0 * kDegToRad));
  if (body_z.z() < cos_max) {
    const double h = std::hypot(body_z.x(), body_z.y());
    const double s = std::sqrt(1.0 - cos_max * cos_max);
    body_z = Vec3(body_z.x() / h * s, body_z.y() / h * s, cos_max);
  }
  // the horizontal acceleration the limited tilt gives (for the anti-windup)
  const Vec3 acc_xy_achieved(-body_z.x() / body_z.z() * kStandardGravity, -body_z.y() / body_z.z() * kStandardGravity,
                             0.0);

  // collective: hover thrust gives 1 g; project onto the body axis
  const double thrust_max =
      std::isfinite(sp.thrust_max) ? std::min(sp.thrust_max, params_.thrust_max) : params_.thrust_max;
  const double thrust_min = std::min(params_.thrust_min, thrust_max);
  const double thrust_vertical = (kStandardGravity - acc_sp.z()) * hover_thrust_ / kStandardGravity;
  double thrust = thrust_vertical / body_z.z();
  const double thrust_unclamped = thrust;
  thrust = std::clamp(thrust, thrust_min, thrust_max);
  out.thrust_saturated = thrust != thrust_unclamped;
  out.thrust = thrust;
  out.a_sp_ned_m_s2 = Vec3(acc_xy_achieved.x(), acc_xy_achieved.y(), acc_sp.z());

  // integrators: horizontal back-calculation against the tilt limit, vertical freeze at the thrust limits
  if (integrate && dt > 0.0) {
    for (int i = 0; i < 2; ++i) {
      const double excess = params_.xy_vel_p > 0.0 ? (acc_sp(i) - acc_xy_achieved(i)) / params_.xy_vel_p : 0.0;
      integral_(i) += params_.xy_vel_i * (v_err(i) - excess) * dt;
      integral_(i) = std::clamp(integral_(i), -5.0, 5.0);
    }
    const bool stop_up = thrust_unclamped >= thrust_max && v_err.z() < 0.0;
    const bool stop_down = thrust_unclamped <= thrust_min && v_err.z() > 0.0;
    if (!stop_up && !stop_down) {
      integral_.z() =
          std::clamp(integral_.z() + params_.z_vel_i * v_err.z() * dt, -0.6 * kStandardGravity, 0.6 * kStandardGravity);
    }
  }

  out.q_sp = attitude_from_body_z(body_z, sp.yaw_rad);
  return out;
}

}  // namespace hilsim::autopilot
