#include "autopilot/navigator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "autopilot/estimator.h"
#include "math/rotation.h"
#include "mavlink/enums.h"

namespace hilsim::autopilot {
Navigator::Navigator(const FlightSettings& settings, const FlightClock& clock, EventQueue& events,
                     const Estimator& estimator, const Home& home)
    : s_(settings), clock_(clock), events_(events), est_(estimator), home_(home) {}

void Navigator::on_mode_entered() {
  nav_kind_prev_ = NavCommand::Kind::kNone;
  nav_seq_prev_ = -2;
}

void Navigator::begin_hold(bool latch_here) {
  hold_latched_ = latch_here;
  hold_point_ = est_.p_ned_m();
  hold_speed_ = s_.xy_cruise;
}

void Navigator::hold_at(const Vec3& p_ned_m) {
  hold_point_ = p_ned_m;
  hold_latched_ = true;
  hold_speed_ = s_.xy_cruise;
}

void Navigator::begin_land() {
  land_hold_z_ = est_.p_ned_m().z();
  land_descending_ = false;
}

void Navigator::start_land_here() {
  hold_point_ = est_.p_ned_m();
  begin_land();
}

void Navigator::begin_rtl() {
  const Vec3 p = est_.p_ned_m();
  rtl_phase_ = RtlPhase::kClimb;
  rtl_start_ = p;
  rtl_alt_z_ = std::min(p.z(), home_.ned_m.z() - s_.rtl_return_alt);
  rtl_phase_since_s_ = clock_.t_s;
}

void Navigator::begin_takeoff(double target_z_ned_m) {
  takeoff_xy_ = est_.p_ned_m();
  takeoff_target_z_ = target_z_ned_m;
}

void Navigator::begin_precision_land() {
  begin_land();
  precland_.start(est_.p_ned_m(), clock_.t_s, false);
}

void Navigator::begin_offboard() { offboard_hold_ = est_.p_ned_m(); }

void Navigator::begin_manual() {
  hold_point_ = est_.p_ned_m();
  manual_xy_latched_ = manual_z_latched_ = false;
}

void Navigator::on_manual(const ManualInput& manual) {
  manual_ = manual;
  manual_rx_us_ = clock_.now_us();
  manual_valid_ = true;
}

void Navigator::yaw_towards(double target, double dt) {
  const double step = s_.yaw_rate_auto * dt;
  const double err = wrap_pi(target - yaw_sp_);
  const double d = std::clamp(err, -step, step);
  yaw_sp_ = wrap_pi(yaw_sp_ + d);
  yaw_rate_ff_ = dt > 0.0 ? d / dt : 0.0;
}

double Navigator::descent_speed() const {
  const double h = est_.distance_to_ground_m();
  if (est_.range_fresh() && h < s_.land_alt3) return s_.land_crawl;
  if (h > s_.land_alt1) return std::max(s_.z_vel_dn, s_.land_speed);
  if (h > s_.land_alt2 && s_.land_alt1 > s_.land_alt2) {
    const double f = (h - s_.land_alt2) / (s_.land_alt1 - s_.land_alt2);
    return s_.land_speed + f * (std::max(s_.z_vel_dn, s_.land_speed) - s_.land_speed);
  }
  return s_.land_speed;
}

void Navigator::hold_demand(FlightDemand& d, double dt) {
  const Vec3 p = est_.p_ned_m();
  d.kind = FlightDemand::Kind::kPosition;
  if (!hold_latched_) {
    // brake, then hold where the vehicle stopped
    d.sp.v_ned_m_s = Vec3::Zero();
    if (est_.v_ned_m_s().norm() < 0.3) {
      hold_latched_ = true;
      hold_point_ = p;
    }
  }
  if (hold_latched_) d.sp.p_ned_m = hold_point_;
  d.sp.speed_xy_max_m_s = hold_speed_;
  (void)dt;
}

void Navigator::land_demand(FlightDemand& d, const Vec3& point, bool goto_first, bool descend, double dt,
                            double descent_scale) {
  const Vec3 p = est_.p_ned_m();
  d.kind = FlightDemand::Kind::kPosition;
  const double dist = std::hypot(point.x() - p.x(), point.y() - p.y());
  if (!land_descending_ && goto_first && dist > 1.0) {
    d.sp.p_ned_m = Vec3(point.x(), point.y(), land_hold_z_);
    d.sp.speed_xy_max_m_s = s_.xy_cruise;
    if (dist > 2.0) yaw_towards(std::atan2(point.y() - p.y(), point.x() - p.x()), dt);
    return;
  }
  d.sp.p_ned_m = Vec3(point.x(), point.y(), kNaN);
  d.sp.speed_xy_max_m_s = s_.xy_cruise;
  if (descend) {
    land_descending_ = true;
    d.sp.v_ned_m_s = Vec3(kNaN, kNaN, descent_speed() * std::clamp(descent_scale, 0.0, 1.0));
    d.sp.speed_down_max_m_s = std::max(s_.z_vel_dn, s_.land_speed);
    d.sp.tilt_max_rad = est_.distance_to_ground_m() < 1.0 ? s_.tilt_land_rad : kNaN;
  } else {
    d.sp.p_ned_m.z() = land_hold_z_;
  }
}

void Navigator::rtl_demand(FlightDemand& d, double dt) {
  const Vec3 p = est_.p_ned_m();
  const double reach_alt = 0.8;
  d.kind = FlightDemand::Kind::kPosition;
  d.sp.speed_xy_max_m_s = s_.xy_cruise;
  auto next = [&](RtlPhase phase) {
    rtl_phase_ = phase;
    rtl_phase_since_s_ = clock_.t_s;
  };
  switch (rtl_phase_) {
    case RtlPhase::kClimb:
      if (std::abs(p.z() - rtl_alt_z_) < reach_alt) {
        next(RtlPhase::kReturn);
        break;
      }
      d.sp.p_ned_m = Vec3(rtl_start_.x(), rtl_start_.y(), rtl_alt_z_);
      return;
    case RtlPhase::kReturn:
      if (std::hypot(home_.ned_m.x() - p.x(), home_.ned_m.y() - p.y()) < std::min(s_.acc_rad, 1.0) &&
          est_.v_ned_m_s().norm() < 0.5) {
        next(RtlPhase::kDescend);
        break;
      }
      d.sp.p_ned_m = Vec3(home_.ned_m.x(), home_.ned_m.y(), rtl_alt_z_);
      if (std::hypot(home_.ned_m.x() - p.x(), home_.ned_m.y() - p.y()) > 2.0) {
        yaw_towards(std::atan2(home_.ned_m.y() - p.y(), home_.ned_m.x() - p.x()), dt);
      }
      return;
    default:
      break;
  }
  const double descend_z = std::max(rtl_alt_z_, home_.ned_m.z() - s_.rtl_descend_alt);
  if (rtl_phase_ == RtlPhase::kDescend) {
    if (std::abs(p.z() - descend_z) < reach_alt) {
      next(RtlPhase::kLoiter);
    } else {
      d.sp.p_ned_m = Vec3(home_.ned_m.x(), home_.ned_m.y(), descend_z);
      return;
    }
  }
  if (rtl_phase_ == RtlPhase::kLoiter) {
    if (s_.rtl_land_delay >= 0.0 && clock_.t_s - rtl_phase_since_s_ >= s_.rtl_land_delay) {
      next(RtlPhase::kLand);
      begin_land();
    } else {
      d.sp.p_ned_m = Vec3(home_.ned_m.x(), home_.ned_m.y(), descend_z);
      return;
    }
  }
  land_demand(d, home_.ned_m, true, true, dt);
}

void Navigator::precland_demand(FlightDemand& d, double dt) {
  const PrecisionLanding::Phase before = precland_.phase();
  const PrecisionLanding::Output out =
      precland_.update(est_.p_ned_m(), est_.v_ned_m_s(), est_.distance_to_ground_m(), clock_.t_s, target_filter_);
  if (precland_.phase() != before) {
    if (precland_.phase() == PrecisionLanding::Phase::kFallback) {
      events_.status_text(kSeverityWarning, "Precision landing: no landing target, landing normally");
    } else {
      events_.status_text(kSeverityInfo, std::string("Precision landing: ") + to_string(precland_.phase()));
    }
  }
  land_demand(d, out.p_xy_ned_m, false, out.descend, dt, out.descent_scale);
}

void Navigator::mission_demand(FlightDemand& d, double dt) {
  MissionContext ctx;
  ctx.t_s = clock_.t_s;
  ctx.p_ned_m = est_.p_ned_m();
  ctx.landed = landed_;
  ctx.frame.geodesy = est_.geodesy();
  ctx.frame.home_alt_msl_m = home_.alt_msl_m;
  ctx.frame.home_ned_m = home_.ned_m;
  ctx.frame.current_ned_m = ctx.p_ned_m;
  MissionStepEvents ev;
  const NavCommand nav = mission_.update(ctx, &ev);
  if (ev.skipped >= 0)
    events_.status_text(kSeverityWarning, "Mission item " + std::to_string(ev.skipped) + ": " + ev.skipped_why);
  if (ev.reached >= 0) events_.push(Event::kMissionItemReached, kSeverityInfo, "Mission item reached", ev.reached);
  if (ev.current >= 0)
    events_.push(Event::kMissionCurrent, kSeverityInfo, "Mission item " + std::to_string(ev.current), ev.current);
  if (ev.finished)
    events_.status_text(kSeverityInfo, landed_ ? "Mission finished, landed" : "Mission finished, loitering");

  const bool entering = nav.kind != nav_kind_prev_ || nav.seq != nav_seq_prev_;
  nav_kind_prev_ = nav.kind;
  nav_seq_prev_ = nav.seq;
  const Vec3 p = est_.p_ned_m();
  switch (nav.kind) {
    case NavCommand::Kind::kNone:
      if (landed_) {
        d.kind = FlightDemand::Kind::kIdle;
      } else {
        if (entering) begin_hold(false);
        hold_demand(d, dt);
      }
      return;
    case NavCommand::Kind::kTakeoff:
      d.kind = FlightDemand::Kind::kPosition;
      d.sp.p_ned_m = nav.p_ned_m;
      d.sp.speed_up_max_m_s = s_.takeoff_speed;
      d.wants_air = true;
      return;
    case NavCommand::Kind::kGoto: {
      d.kind = FlightDemand::Kind::kPosition;
      d.sp.p_ned_m = nav.p_ned_m;
      d.sp.speed_xy_max_m_s = std::isfinite(nav.speed_m_s) ? std::min(nav.speed_m_s, s_.xy_vel_max) : s_.xy_cruise;
      d.wants_air = true;
      const double dist = std::hypot(nav.p_ned_m.x() - p.x(), nav.p_ned_m.y() - p.y());
      if (std::isfinite(nav.yaw_rad)) {
        yaw_towards(nav.yaw_rad, dt);
      } else if (dist > 2.0) {
        yaw_towards(std::atan2(nav.p_ned_m.y() - p.y(), nav.p_ned_m.x() - p.x()), dt);
      }
      return;
    }
    case NavCommand::Kind::kLoiter:
      d.kind = FlightDemand::Kind::kPosition;
      d.sp.p_ned_m = nav.p_ned_m;
      d.sp.speed_xy_max_m_s = s_.xy_cruise;
      if (std::isfinite(nav.yaw_rad)) yaw_towards(nav.yaw_rad, dt);
      return;
    case NavCommand::Kind::kLand:
      if (entering) {
        begin_land();
        target_filter_.reset();
        if (nav.precision_land > 0)
          precland_.start(p, clock_.t_s, nav.precision_land == 2);
        else
          precland_.stop();
      }
      if (precland_.active()) {
        // fly to the item first, then look for the target
        if (!land_descending_ && std::hypot(nav.p_ned_m.x() - p.x(), nav.p_ned_m.y() - p.y()) > 1.0 &&
            precland_.phase() == PrecisionLanding::Phase::kSearch && !target_filter_.valid(clock_.t_s, 1.0)) {
          land_demand(d, nav.p_ned_m, true, false, dt);
          return;
        }
        precland_demand(d, dt);
        return;
      }
      land_demand(d, nav.p_ned_m, true, true, dt);
      return;
    case NavCommand::Kind::kReturn:
      if (entering) begin_rtl();
      rtl_demand(d, dt);
      return;
  }
}

void Navigator::offboard_demand(FlightDemand& d, double dt) {
  const Vec3 p = est_.p_ned_m();
  d.kind = FlightDemand::Kind::kPosition;
  for (int i = 0; i < 3; ++i) {
    d.sp.p_ned_m(i) = offboard_.p(i);
    d.sp.v_ned_m_s(i) = offboard_.v(i);
    d.sp.a_ned_m_s2(i) = std::isfinite(offboard_.a(i)) ? offboard_.a(i) : 0.0;
    // an axis with neither position nor velocity holds where offboard began
    if (!std::isfinite(offboard_.p(i)) && !std::isfinite(offboard_.v(i))) d.sp.p_ned_m(i) = offboard_hold_(i);
  }
  d.sp.speed_xy_max_m_s = s_.xy_vel_max;
  if (std::isfinite(offboard_.yaw)) {
    yaw_sp_ = wrap_pi(offboard_.yaw);
    yaw_rate_ff_ = std::isfinite(offboard_.yaw_rate) ? offboard_.yaw_rate : 0.0;
  } else if (std::isfinite(offboard_.yaw_rate)) {
    yaw_sp_ = wrap_pi(yaw_sp_ + offboard_.yaw_rate * dt);
    yaw_rate_ff_ = offboard_.yaw_rate;
  }
  const bool up_p = std::isfinite(d.sp.p_ned_m.z()) && d.sp.p_ned_m.z() < p.z() - 0.3;
  const bool up_v = std::isfinite(d.sp.v_ned_m_s.z()) && d.sp.v_ned_m_s.z() < -0.2;
  d.wants_air = up_p || up_v;
}

void Navigator::manual_demand(FlightDemand& d, double dt) {
  auto dz = [&](double v) {
    const double a = std::abs(v);
    if (a <= s_.hold_dz) return 0.0;
    return std::copysign((a - s_.hold_dz) / (1.0 - s_.hold_dz), v);
  };
  const double x = dz(std::clamp(manual_.x, -1.0, 1.0));
  const double y = dz(std::clamp(manual_.y, -1.0, 1.0));
  const double r = dz(std::clamp(manual_.r, -1.0, 1.0));
  const double throttle = std::clamp(manual_.z, 0.0, 1.0);
  const double climb = dz(2.0 * (throttle - 0.5));  // up positive
  const Vec3 p = est_.p_ned_m();
  const Vec3 v = est_.v_ned_m_s();

  yaw_sp_ = wrap_pi(yaw_sp_ + r * s_.man_yaw_rate * dt);
  yaw_rate_ff_ = r * s_.man_yaw_rate;

  if (mode_ == FlightMode::kManual) {
    // stabilised: stick tilt and throttle, hover thrust at mid stick
    d.kind = FlightDemand::Kind::kAttitude;
    d.q = quat_from_euler({y * s_.man_tilt_rad, -x * s_.man_tilt_rad, yaw_sp_});
    const double thr_min = thrust_min_;
    const double thr_max = thrust_max_;
    d.thrust = throttle < 0.5 ? thr_min + (hover_thrust_ - thr_min) * throttle / 0.5
                              : hover_thrust_ + (thr_max - hover_thrust_) * (throttle - 0.5) / 0.5;
    d.wants_air = throttle > 0.15;
    return;
  }

  // vertical: climb rate from the stick, altitude held when centred
  d.kind = mode_ == FlightMode::kAltitude ? FlightDemand::Kind::kAttitude : FlightDemand::Kind::kPosition;
  if (climb != 0.0) {
    manual_z_latched_ = false;
    d.sp.v_ned_m_s.z() = -climb * (climb > 0.0 ? s_.z_vel_up : s_.z_vel_dn);
  } else {
    if (!manual_z_latched_ && std::abs(v.z()) < 0.3) {
      manual_z_latched_ = true;
      hold_point_.z() = p.z();
    }
    if (manual_z_latched_)
      d.sp.p_ned_m.z() = hold_point_.z();
    else
      d.sp.v_ned_m_s.z() = 0.0;
  }
  d.wants_air = throttle > 0.65;

  if (mode_ == FlightMode::kAltitude) {
    d.altitude_loop = true;
    d.q = quat_from_euler({y * s_.man_tilt_rad, -x * s_.man_tilt_rad, yaw_sp_});
    // no horizontal control: follow the present velocity so the loop asks no tilt
    d.sp.v_ned_m_s.x() = v.x();
    d.sp.v_ned_m_s.y() = v.y();
    return;
  }
  // position mode: stick = velocity in the heading frame, position held when centred
  if (x != 0.0 || y != 0.0) {
    manual_xy_latched_ = false;
    const double c = std::cos(yaw_sp_), sn = std::sin(yaw_sp_);
    d.sp.v_ned_m_s.x() = (c * x - sn * y) * s_.vel_manual;
    d.sp.v_ned_m_s.y() = (sn * x + c * y) * s_.vel_manual;
  } else {
    if (!manual_xy_latched_ && std::hypot(v.x(), v.y()) < 0.3) {
      manual_xy_latched_ = true;
      hold_point_.x() = p.x();
      hold_point_.y() = p.y();
    }
    if (manual_xy_latched_) {
      d.sp.p_ned_m.x() = hold_point_.x();
      d.sp.p_ned_m.y() = hold_point_.y();
    } else {
      d.sp.v_ned_m_s.x() = 0.0;
      d.sp.v_ned_m_s.y() = 0.0;
    }
  }
  d.sp.speed_xy_max_m_s = s_.vel_manual;
}

FlightDemand Navigator::navigate(FlightMode mode, bool landed, double dt, std::optional<FlightMode>* next_mode) {
  mode_ = mode;
  landed_ = landed;
  FlightDemand d;
  d.sp.speed_xy_max_m_s = s_.xy_cruise;
  d.sp.speed_up_max_m_s = s_.z_vel_up;
  d.sp.speed_down_max_m_s = s_.z_vel_dn;
  yaw_rate_ff_ = 0.0;

  switch (mode_) {
    case FlightMode::kHold:
      if (landed_) return d;
      hold_demand(d, dt);
      break;
    case FlightMode::kTakeoff: {
      const Vec3 p = est_.p_ned_m();
      d.kind = FlightDemand::Kind::kPosition;
      d.sp.p_ned_m = Vec3(takeoff_xy_.x(), takeoff_xy_.y(), takeoff_target_z_);
      d.sp.speed_up_max_m_s = s_.takeoff_speed;
      d.wants_air = true;
      if (!landed_ && std::abs(p.z() - takeoff_target_z_) < 0.3) {
        *next_mode = FlightMode::kHold;
        hold_at(Vec3(takeoff_xy_.x(), takeoff_xy_.y(), takeoff_target_z_));
        events_.status_text(kSeverityInfo, "Takeoff complete");
      }
      break;
    }
    case FlightMode::kMission:
      mission_demand(d, dt);
      break;
    case FlightMode::kReturn:
      if (landed_) return d;
      rtl_demand(d, dt);
      break;
    case FlightMode::kLand:
      if (landed_) return d;
      if (est_.position_valid()) {
        land_demand(d, Vec3(hold_point_.x(), hold_point_.y(), 0.0), false, true, dt);
      } else {
        // no position: level descent, velocity damped as well as the estimate allows
        d.kind = FlightDemand::Kind::kPosition;
        d.sp.v_ned_m_s = Vec3(0.0, 0.0, descent_speed());
      }
      break;
    case FlightMode::kPrecisionLand:
      if (landed_) return d;
      precland_demand(d, dt);
      break;
    case FlightMode::kOffboard:
      offboard_demand(d, dt);
      break;
    case FlightMode::kManual:
    case FlightMode::kAltitude:
    case FlightMode::kPosition:
      manual_demand(d, dt);
      break;
  }
  d.sp.yaw_rad = yaw_sp_;
  d.sp.yaw_rate_rad_s = yaw_rate_ff_;
  return d;
}

void Navigator::on_position_target(const PositionTarget& target) {
  const Vec3 p_now = est_.p_ned_m();
  const double yaw = est_.yaw_rad();
  Mat3 r = Mat3::Identity();
  Vec3 p_base = Vec3::Zero();
  switch (target.frame) {
    case mav_frame::kLocalNed:
      break;
    case mav_frame::kLocalOffsetNed:
      p_base = p_now;
      break;
    case mav_frame::kBodyNed:
    case mav_frame::kBodyOffsetNed:
      p_base = p_now;
      r = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
      break;
    default:
      return;  // unsupported frame: ignored
  }
  const std::uint16_t mask = target.type_mask;
  Offboard o;
  const Vec3 p = p_base + r * target.p_ned_m;
  const Vec3 v = r * target.v_ned_m_s;
  const Vec3 a = r * target.a_ned_m_s2;
  const std::uint16_t ignore_p[3] = {mavlink::POSITION_TARGET_TYPEMASK_X_IGNORE,
                                     mavlink::POSITION_TARGET_TYPEMASK_Y_IGNORE,
                                     mavlink::POSITION_TARGET_TYPEMASK_Z_IGNORE};
  const std::uint16_t ignore_v[3] = {mavlink::POSITION_TARGET_TYPEMASK_VX_IGNORE,
                                     mavlink::POSITION_TARGET_TYPEMASK_VY_IGNORE,
                                     mavlink::POSITION_TARGET_TYPEMASK_VZ_IGNORE};
  const std::uint16_t ignore_a[3] = {mavlink::POSITION_TARGET_TYPEMASK_AX_IGNORE,
                                     mavlink::POSITION_TARGET_TYPEMASK_AY_IGNORE,
                                     mavlink::POSITION_TARGET_TYPEMASK_AZ_IGNORE};
  for (int i = 0; i < 3; ++i) {
    if (!(mask & ignore_p[i])) o.p(i) = p(i);
    if (!(mask & ignore_v[i])) o.v(i) = v(i);
    if (!(mask & ignore_a[i])) o.a(i) = a(i);
  }
  if (!(mask & mavlink::POSITION_TARGET_TYPEMASK_YAW_IGNORE)) o.yaw = target.yaw_rad;
  if (!(mask & mavlink::POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE)) o.yaw_rate = target.yaw_rate_rad_s;
  o.rx_us = clock_.now_us();
  o.valid = true;
  offboard_ = o;
}

void Navigator::on_landing_target(const LandingTargetInput& target) {
  if (!est_.aligned()) return;
  // the vehicle's state when the measurement was taken (within the last half second)
  const std::uint64_t now = clock_.now_us();
  const std::uint64_t t = target.t_us <= now && target.t_us + 500000 >= now ? target.t_us : now;
  Vec3 p_vehicle;
  Quat q_vehicle;
  est_.past_state(t, &p_vehicle, &q_vehicle);
  Vec3 target_ned;
  double distance = 0.0;
  if (target.position_valid) {
    switch (target.frame) {
      case mav_frame::kLocalNed:
        target_ned = target.p_m;
        distance = (target_ned - p_vehicle).norm();
        break;
      case mav_frame::kLocalOffsetNed:
        target_ned = p_vehicle + target.p_m;
        distance = target.p_m.norm();
        break;
      case mav_frame::kBodyFrd:
      case mav_frame::kBodyNed:
      case mav_frame::kBodyOffsetNed:
        target_ned = p_vehicle + q_vehicle * target.p_m;
        distance = target.p_m.norm();
        break;
      default:
        return;
    }
  } else {
    if (!(target.distance_m > 0.0) || !std::isfinite(target.angle_x_rad) || !std::isfinite(target.angle_y_rad)) return;
    const Vec3 dir = Vec3(std::tan(target.angle_x_rad), std::tan(target.angle_y_rad), 1.0).normalized();
    target_ned = p_vehicle + q_vehicle * (dir * target.distance_m);
    distance = target.distance_m;
  }
  if (!target_ned.allFinite()) return;
  target_filter_.update(target_ned, distance, seconds(now));
}

}  // namespace hilsim::autopilot
