#include "autopilot/control_cascade.h"

#include <algorithm>
#include <cmath>

#include "autopilot/estimator.h"

namespace hilsim::autopilot {

ControlCascade::ControlCascade(const Airframe& airframe, const FlightSettings& settings)
    : airframe_(airframe), s_(settings), mixer_(airframe), hover_thrust_(settings.hover_thrust) {}

void ControlCascade::apply_settings() {
  hover_estimator_.set_params(s_.hte);
  if (!s_.use_hover_estimator) hover_thrust_ = s_.hover_thrust;
}

void ControlCascade::reset_loops() {
  takeoff_in_progress_ = false;
  rate_control_.reset();
  position_control_.reset(Vec3::Zero());
}

void ControlCascade::disarmed(const Estimator& estimator) {
  outputs_.fill(0.0);
  sp_.thrust = 0.0;
  sp_.descent_requested = false;
  rate_control_.reset();
  position_control_.reset(Vec3::Zero());
  sp_.q_ned_body = estimator.q_ned_body();
}

bool ControlCascade::update(const FlightDemand& demand, const Estimator& estimator, bool landed, bool ground_contact,
                            double dt) {
  const Vec3 p = estimator.p_ned_m();
  const Vec3 v = estimator.v_ned_m_s();
  const Quat q = estimator.q_ned_body();
  const Vec3 omega = estimator.omega_body_rad_s();

  // on the ground: idle, unless the mode wants to take off
  if (landed && !(demand.wants_air && demand.kind != FlightDemand::Kind::kIdle)) {
    takeoff_in_progress_ = false;
    rate_control_.reset();
    position_control_.reset(Vec3::Zero());
    sp_.thrust = 0.0;
    sp_.q_ned_body = q;
    sp_.rate_body_rad_s.setZero();
    sp_.v_ned_m_s.setZero();
    sp_.p_ned_m = p;
    sp_.descent_requested = false;
    for (int i = 0; i < mixer_.rotor_count(); ++i) outputs_[static_cast<std::size_t>(i)] = 0.0;
    return false;
  }
  if (landed && !takeoff_in_progress_) {
    takeoff_in_progress_ = true;
    takeoff_ramp_ = s_.takeoff_ramp_s > 0.0 ? 0.0 : 1.0;
    position_control_.reset(Vec3::Zero());
    rate_control_.reset();
  }
  if (takeoff_in_progress_) {
    takeoff_ramp_ = std::min(1.0, takeoff_ramp_ + (s_.takeoff_ramp_s > 0.0 ? dt / s_.takeoff_ramp_s : 1.0));
    if (!landed) takeoff_in_progress_ = false;
  }

  const bool integrate = !landed;
  PositionSetpoint sp = demand.sp;
  if (takeoff_in_progress_) {
    sp.thrust_max = std::max(takeoff_ramp_ * position_control_.params().thrust_max, 0.0);
    sp.tilt_max_rad = s_.tilt_land_rad;
  }
  // touchdown: once the ground holds the vehicle, ramp the thrust down for the landing detector
  if (ground_contact && sp_.descent_requested) {
    if (touchdown_ramp_ >= 1.0) touchdown_thrust_ = std::max(sp_.thrust, position_control_.params().thrust_min);
    touchdown_ramp_ = std::max(0.0, touchdown_ramp_ - dt / 1.0);
    sp.thrust_max = std::min(std::isfinite(sp.thrust_max) ? sp.thrust_max : 1.0, touchdown_thrust_ * touchdown_ramp_);
    sp.tilt_max_rad = s_.tilt_land_rad;
  } else {
    touchdown_ramp_ = 1.0;
  }

  // filtered acceleration for the velocity D term and the hover estimate
  const double alpha = dt / (1.0 / (2.0 * kPi * 5.0) + dt);
  a_filtered_ += alpha * (estimator.a_ned_m_s2() - a_filtered_);

  double thrust = 0.0;
  if (demand.kind == FlightDemand::Kind::kPosition || demand.altitude_loop) {
    const PositionControlOutput out = position_control_.update(sp, p, v, a_filtered_, dt, integrate);
    thrust = out.thrust;
    sp_.q_ned_body = out.q_sp;
    sp_.v_ned_m_s = out.v_sp_ned_m_s;
    sp_.p_ned_m = sp.p_ned_m;
    sp_.descent_requested = out.v_sp_ned_m_s.z() > 0.15;
    if (demand.altitude_loop) {
      // stick tilt, thrust from the altitude loop projected onto it
      sp_.q_ned_body = demand.q;
      const double cos_tilt = std::max((demand.q * Vec3::UnitZ()).z(), 0.5);
      thrust = std::clamp(out.thrust * out.q_sp.toRotationMatrix()(2, 2) / cos_tilt,
                          position_control_.params().thrust_min, position_control_.params().thrust_max);
    }
  } else {
    sp_.q_ned_body = demand.q;
    thrust = demand.thrust;
    sp_.descent_requested = demand.thrust < 0.5 * hover_thrust_;
    sp_.v_ned_m_s = v;
    sp_.p_ned_m = p;
  }
  sp_.thrust = thrust;

  // hover thrust estimate (PX4's mc_hover_thrust_estimator): in the air, not
  // while taking off or touching down, from the thrust's vertical part and the
  // vertical acceleration it gave
  if (s_.use_hover_estimator && !landed && !takeoff_in_progress_ && touchdown_ramp_ >= 1.0) {
    const double vertical = thrust_prev_ * q.toRotationMatrix()(2, 2);
    hover_estimator_.update(vertical, estimator.a_ned_m_s2().z(), v.z(), std::hypot(v.x(), v.y()), dt);
    hover_thrust_ = hover_estimator_.hover_thrust();
  }
  thrust_prev_ = thrust;
  position_control_.set_hover_thrust(hover_thrust_);

  // attitude and rate loops, mixer
  sp_.rate_body_rad_s = attitude_control_.update(q, sp_.q_ned_body, demand.sp.yaw_rate_rad_s);
  const Vec3 alpha_sp = rate_control_.update(sp_.rate_body_rad_s, omega, dt, integrate);
  const Vec3& j = airframe_.rate_loop_inertia_kg_m2;
  const Vec3 j_omega = j.cwiseProduct(omega);
  const Vec3 torque = j.cwiseProduct(alpha_sp) + omega.cross(j_omega);
  const MixerResult mix = mixer_.mix(torque, thrust * airframe_.max_collective_thrust_n(), outputs_);
  rate_control_.set_saturation(mix.roll_pitch_scale < 1.0, mix.yaw_scale < 1.0);
  return true;
}

}  // namespace hilsim::autopilot
