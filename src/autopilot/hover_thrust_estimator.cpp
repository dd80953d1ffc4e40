#include "autopilot/hover_thrust_estimator.h"

#include <algorithm>
#include <cmath>

namespace hilsim::autopilot {

HoverThrustEstimator::HoverThrustEstimator(const HoverThrustEstimatorParams& params) : params_(params) { reset(); }

void HoverThrustEstimator::set_params(const HoverThrustEstimatorParams& params) {
  const bool restart = params.hover_thrust != params_.hover_thrust;
  params_ = params;
  if (restart) reset();
}

void HoverThrustEstimator::reset() {
  h_ = params_.hover_thrust;
  p_ = params_.initial_error * params_.initial_error;
  accel_var_ = params_.initial_accel_noise_m_s2 * params_.initial_accel_noise_m_s2;
  innovation_ = 0.0;
}

double HoverThrustEstimator::stddev() const { return std::sqrt(std::max(p_, 0.0)); }

bool HoverThrustEstimator::valid() const { return stddev() < 0.25 * params_.initial_error; }

double HoverThrustEstimator::accel_noise_m_s2() const { return std::sqrt(std::max(accel_var_, 0.0)); }

bool HoverThrustEstimator::update(double vertical_thrust, double a_down, double v_down, double v_horizontal, double dt,
                                  double g) {
  if (!(dt > 0.0) || !std::isfinite(vertical_thrust) || !std::isfinite(a_down)) return false;
  // predict: a random walk
  p_ += params_.process_noise * params_.process_noise * dt;
  if (std::abs(v_down) > params_.max_vertical_speed_m_s || v_horizontal > params_.max_horizontal_speed_m_s) {
    return false;
  }
  // measure: a_z = g (1 - T_z / h)
  const double h = std::max(h_, 1e-3);
  const double predicted = g * (1.0 - vertical_thrust / h);
  const double jacobian = g * vertical_thrust / (h * h);
  innovation_ = a_down - predicted;
  const double hph = jacobian * jacobian * p_;
  const double s = hph + accel_var_;
  // the acceleration noise from the innovations (their variance less the state's part)
  const double alpha = dt / (params_.noise_time_constant_s + dt);
  const double noise_sample = std::clamp(innovation_ * innovation_ - hph, 0.01, 100.0);
  if (innovation_ * innovation_ > params_.gate_sigma * params_.gate_sigma * s) {
    ++rejected_;
    // a rejected sample still says the noise is larger than thought
    accel_var_ += alpha * (std::min(noise_sample, 4.0 * accel_var_) - accel_var_);
    return false;
  }
  accel_var_ += alpha * (noise_sample - accel_var_);
  const double k = p_ * jacobian / s;
  h_ += k * innovation_;
  p_ = std::max((1.0 - k * jacobian) * p_, 1e-8);
  const double lo = std::max(params_.hover_thrust - params_.range, 0.05);
  const double hi = std::min(params_.hover_thrust + params_.range, 0.95);
  h_ = std::clamp(h_, lo, hi);
  return true;
}

}  // namespace hilsim::autopilot
