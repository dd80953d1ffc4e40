#include "autopilot/precision_landing.h"

#include <algorithm>
#include <cmath>

namespace hilsim::autopilot {

void LandingTargetFilter::update(const Vec3& target, double distance_m, double t_s) {
  if (!target.allFinite()) return;
  const double sigma = params_.measurement_uncertainty * std::max(distance_m, 1.0);
  const double r = sigma * sigma;
  if (!initialised_) {
    x_ = target;
    var_ = Vec3::Constant(r);
    last_t_s_ = t_s;
    initialised_ = true;
    return;
  }
  // predict: random walk over the time since the last measurement
  const double dt = std::max(t_s - last_t_s_, 0.0);
  var_ += Vec3::Constant(params_.position_drift_m_s * params_.position_drift_m_s * dt);
  for (int i = 0; i < 3; ++i) {
    const double k = var_(i) / (var_(i) + r);
    x_(i) += k * (target(i) - x_(i));
    var_(i) *= 1.0 - k;
  }
  last_t_s_ = t_s;
}

void PrecisionLanding::start(const Vec3& p, double t_s, bool required) {
  phase_ = Phase::kSearch;
  phase_since_s_ = t_s;
  required_ = required;
  hold_ned_m_ = p;
  last_target_ned_m_ = p;
}

PrecisionLanding::Output PrecisionLanding::update(const Vec3& p, const Vec3& v, double distance_to_ground_m, double t_s,
                                                  const LandingTargetFilter& target) {
  Output out;
  const bool visible = target.valid(t_s, params_.target_timeout_s);
  if (visible) last_target_ned_m_ = target.position_ned_m();
  const Vec3 to_target = last_target_ned_m_ - p;
  const double horizontal_error = std::hypot(to_target.x(), to_target.y());
  const double speed = std::hypot(v.x(), v.y());
  auto enter = [&](Phase phase) {
    phase_ = phase;
    phase_since_s_ = t_s;
    if (phase == Phase::kFallback) hold_ned_m_ = p;
  };

  switch (phase_) {
    case Phase::kIdle:
      out.p_xy_ned_m = p;
      return out;
    case Phase::kSearch:
      if (visible) {
        enter(Phase::kHorizontalApproach);
      } else if (!required_ && t_s - phase_since_s_ > params_.search_timeout_s) {
        enter(Phase::kFallback);
      }
      break;
    case Phase::kHorizontalApproach:
      if (!visible) {
        enter(Phase::kFallback);
      } else if (horizontal_error < params_.acceptance_radius_m && speed < 0.3) {
        enter(Phase::kDescend);
      }
      break;
    case Phase::kDescend:
      if (!visible) {
        enter(Phase::kFallback);
      } else if (distance_to_ground_m < params_.final_approach_alt_m) {
        enter(Phase::kFinalApproach);
      } else if (horizontal_error > 2.0 * params_.acceptance_radius_m && distance_to_ground_m > 0.5) {
        enter(Phase::kHorizontalApproach);
      }
      break;
    case Phase::kFinalApproach:
    case Phase::kFallback:
      break;
  }

  switch (phase_) {
    case Phase::kSearch:
    case Phase::kFallback:
      out.p_xy_ned_m = hold_ned_m_;
      out.descend = phase_ == Phase::kFallback;
      break;
    case Phase::kHorizontalApproach:
      out.p_xy_ned_m = last_target_ned_m_;
      out.descend = false;
      break;
    case Phase::kDescend: {
      out.p_xy_ned_m = last_target_ned_m_;
      out.descend = true;
      const double full = 0.25 * params_.acceptance_radius_m, stop = 0.5 * params_.acceptance_radius_m;
      out.descent_scale = stop > full ? std::clamp((stop - horizontal_error) / (stop - full), 0.0, 1.0) : 1.0;
      break;
    }
    case Phase::kFinalApproach:
      out.p_xy_ned_m = last_target_ned_m_;
      out.descend = true;
      break;
    case Phase::kIdle:
      out.p_xy_ned_m = p;
      break;
  }
  return out;
}

const char* to_string(PrecisionLanding::Phase phase) {
  switch (phase) {
    case PrecisionLanding::Phase::kIdle:
      return "idle";
    case PrecisionLanding::Phase::kSearch:
      return "search";
    case PrecisionLanding::Phase::kHorizontalApproach:
      return "horizontal approach";
    case PrecisionLanding::Phase::kDescend:
      return "descend above target";
    case PrecisionLanding::Phase::kFinalApproach:
      return "final approach";
    case PrecisionLanding::Phase::kFallback:
      return "fallback land";
  }
  return "?";
}

}  // namespace hilsim::autopilot
