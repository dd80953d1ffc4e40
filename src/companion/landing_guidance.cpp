#include "companion/landing_guidance.h"

#include <algorithm>
#include <cmath>

namespace hilsim::companion {

const char* to_string(GuidanceMethod m) { return m == GuidanceMethod::kOffboard ? "offboard" : "landing-target"; }

const char* to_string(LandingGuidance::Phase p) {
  switch (p) {
    case LandingGuidance::Phase::kWait:
      return "wait";
    case LandingGuidance::Phase::kSearch:
      return "search";
    case LandingGuidance::Phase::kAlign:
      return "align";
    case LandingGuidance::Phase::kDescend:
      return "descend";
    case LandingGuidance::Phase::kLand:
      return "land";
    case LandingGuidance::Phase::kHold:
      return "hold";
    case LandingGuidance::Phase::kDone:
      return "done";
  }
  return "?";
}

void LandingGuidance::on_pad(double t_s, const Vec3& pad) {
  if (!pad.allFinite()) return;
  if (have_pad_ && (pad - pad_ned_m_).head<2>().norm() > config_.jump_reject_m && t_s - last_pad_s_ < 1.0) {
    // an outlier, unless the pad really is elsewhere (then it keeps coming)
    if (++rejected_in_row_ < 4) return;
    n_window_ = 0;
  }
  rejected_in_row_ = 0;
  if (have_pad_ && t_s > last_pad_s_) {
    const double dt = std::min(t_s - last_pad_s_, 5.0);
    interval_s_ = interval_s_ > 0 ? 0.8 * interval_s_ + 0.2 * dt : dt;
  }
  window_[next_window_] = pad;
  next_window_ = (next_window_ + 1) % kWindow;
  n_window_ = std::min(n_window_ + 1, kWindow);
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < n_window_; ++i) sum += window_[(next_window_ - 1 - i + kWindow) % kWindow];
  pad_ned_m_ = sum / n_window_;
  have_pad_ = true;
  last_pad_s_ = t_s;
}

void LandingGuidance::enter(Phase p, double t_s, Output& out, const char* event) {
  phase_ = p;
  phase_since_s_ = t_s;
  out.event = event;
}

Vec3 LandingGuidance::search_point(double t_s) const {
  // an expanding square around the takeover point: legs L, L, 2L, 2L, 3L, ...
  // flown at 1 m/s; the point moves along it
  const double speed = 1.0;
  double s = std::max(0.0, t_s - phase_since_s_) * speed;
  Vec3 p = takeover_ned_m_;
  const Vec3 dirs[4] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)};
  for (int leg = 0; leg < 64; ++leg) {
    const double len = config_.search_leg_m * (leg / 2 + 1);
    const double d = std::min(s, len);
    p += dirs[leg % 4] * d;
    s -= d;
    if (s <= 0) break;
  }
  p.z() = z_sp_ned_m_;
  return p;
}

LandingGuidance::Output LandingGuidance::update(const Vehicle& v) {
  Output out;
  const double t = v.t_s;
  const double dt = std::clamp(t - last_update_s_, 0.0, 0.2);
  last_update_s_ = t;
  if (config_.method != GuidanceMethod::kOffboard) return out;
  const double since_pad = t - last_pad_s_;
  const bool fresh = have_pad_ && since_pad <= std::max(config_.lost_pause_s, 2.5 * interval_s_);
  switch (phase_) {
    case Phase::kWait:
      if (v.armed && v.in_air && v.at_last_item && v.v_ned_m_s.norm() < config_.settle_speed_m_s) {
        takeover_ned_m_ = v.p_ned_m;
        z_sp_ned_m_ = v.p_ned_m.z();
        yaw_sp_rad_ = v.yaw_rad;
        enter(fresh ? Phase::kAlign : Phase::kSearch, t, out,
              fresh ? "takeover: pad in view, aligning" : "takeover: searching for the pad");
      }
      break;
    case Phase::kSearch:
      if (fresh) {
        enter(Phase::kAlign, t, out, "pad found: aligning");
      } else if (t - phase_since_s_ > config_.search_timeout_s) {
        enter(Phase::kHold, t, out, "no pad found: holding");
        out.request_hold = true;
      }
      break;
    case Phase::kAlign:
    case Phase::kDescend: {
      if (since_pad > config_.lost_abort_s) {
        enter(Phase::kHold, t, out, "pad lost: holding");
        out.request_hold = true;
        break;
      }
      const double off = (v.p_ned_m - pad_ned_m_).head<2>().norm();
      const double height = pad_ned_m_.z() - v.p_ned_m.z();
      if (phase_ == Phase::kAlign && fresh && off < config_.align_radius_m) {
        enter(Phase::kDescend, t, out, "over the pad: descending");
      } else if (phase_ == Phase::kDescend) {
        if (height < config_.land_height_m) {
          enter(Phase::kLand, t, out, "low over the pad: landing");
          out.request_land = true;
          break;
        }
        // descend only while over the pad and seeing it
        if (fresh && off < 2 * config_.align_radius_m) {
          const double rate = height > config_.slow_height_m ? config_.descent_fast_m_s : config_.descent_slow_m_s;
          // the setpoint leads the vehicle by at most a second of descent
          z_sp_ned_m_ = std::min(z_sp_ned_m_ + rate * dt, v.p_ned_m.z() + rate);
        } else if (!fresh) {
          z_sp_ned_m_ = std::min(z_sp_ned_m_, v.p_ned_m.z());
        }
      }
      break;
    }
    case Phase::kLand:
      if (!v.armed) enter(Phase::kDone, t, out, "landed and disarmed");
      break;
    case Phase::kHold:
    case Phase::kDone:
      break;
  }
  switch (phase_) {
    case Phase::kSearch:
      out.setpoint = true;
      out.p_ned_m = search_point(t);
      break;
    case Phase::kAlign:
    case Phase::kDescend:
      out.setpoint = true;
      out.p_ned_m = Vec3(pad_ned_m_.x(), pad_ned_m_.y(), z_sp_ned_m_);
      break;
    default:
      break;
  }
  out.yaw_rad = yaw_sp_rad_;
  // the autopilot accepts offboard only with setpoints already flowing
  out.request_offboard = out.setpoint && t - phase_since_s_ > 0.3 && t - phase_since_s_ < 3.0;
  return out;
}

}  // namespace hilsim::companion
