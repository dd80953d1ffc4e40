#include "autopilot/rate_control.h"

#include <algorithm>
#include <cmath>

namespace hilsim::autopilot {

Vec3 RateControl::update(const Vec3& rate_sp, const Vec3& rate, double dt, bool integrate) {
  const Vec3 error = rate_sp - rate;

  // derivative of the measurement, first-order low-pass
  if (have_last_ && dt > 0.0) {
    const Vec3 raw = (rate - last_rate_) / dt;
    const double rc = 1.0 / (2.0 * kPi * std::max(params_.d_cutoff_hz, 1.0));
    const double alpha = dt / (rc + dt);
    d_rate_ += alpha * (raw - d_rate_);
  }
  last_rate_ = rate;
  have_last_ = true;

  const Vec3 out =
      params_.p.cwiseProduct(error) + integral_ - params_.d.cwiseProduct(d_rate_) + params_.ff.cwiseProduct(rate_sp);

  // integrate; when saturated only let the integrator shrink
  if (integrate && dt > 0.0) {
    for (int axis = 0; axis < 3; ++axis) {
      const bool saturated = axis < 2 ? saturated_rp_ : saturated_yaw_;
      const double step = params_.i(axis) * error(axis) * dt;
      if (saturated && step * integral_(axis) > 0.0) continue;
      integral_(axis) =
          std::clamp(integral_(axis) + step, -params_.integrator_limit(axis), params_.integrator_limit(axis));
    }
  }
  return out;
}

}  // namespace hilsim::autopilot
