#include "sim/wind.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hilsim::sim {
namespace {

constexpr double kFeetPerMeter = 1.0 / 0.3048;
constexpr double kSqrt3 = 1.7320508075688772;

// the height change that triggers new Dryden scales (m)
constexpr double kRescaleHeightStepM = 0.25;

// integral_0^a s^k e^{-2s} ds for k = 1, 2, by series when a is small (no cancellation)
double moment_e2s(int k, double a) {
  if (a < 0.1) {
    double sum = 0.0, term = 1.0;  // term = (-2)^j / j!
    double a_pow = k == 1 ? a * a : a * a * a;  // a^(j + k + 1)
    for (int j = 0; j < 12; ++j) {
      sum += term * a_pow / (j + k + 1);
      term *= -2.0 / (j + 1);
      a_pow *= a;
    }
    return sum;
  }
  const double e = std::exp(-2.0 * a);
  if (k == 1) return (1.0 - e * (1.0 + 2.0 * a)) / 4.0;
  return (1.0 - e * (1.0 + 2.0 * a + 2.0 * a * a)) / 4.0;
}

}  // namespace

DrydenParameters dryden_low_altitude(double height_agl_m, double wind_speed_20ft_m_s) {
  const double h_ft = std::clamp(height_agl_m * kFeetPerMeter, 10.0, 1000.0);
  const double k = 0.177 + 0.000823 * h_ft;
  DrydenParameters p;
  p.sigma_w_m_s = 0.1 * std::max(0.0, wind_speed_20ft_m_s);
  p.sigma_u_m_s = p.sigma_w_m_s / std::pow(k, 0.4);
  p.sigma_v_m_s = p.sigma_u_m_s;
  p.length_w_m = h_ft / kFeetPerMeter;
  p.length_u_m = h_ft / std::pow(k, 1.2) / kFeetPerMeter;
  p.length_v_m = p.length_u_m;
  return p;
}

WindModel::WindModel(const WindConfig& config, std::uint64_t seed)
    : config_(config), gust_rng_(Rng::derive_seed(seed, 1)), turbulence_rng_(Rng::derive_seed(seed, 2)) {
  const GustConfig& g = config_.gust;
  if (g.enabled && (!(g.duration_s > 0.0) || !(g.mean_interval_s > 0.0) || g.amplitude_m_s < 0.0))
    throw std::invalid_argument("WindModel: gust duration and mean interval must be positive, amplitude >= 0");
  const TurbulenceConfig& tc = config_.turbulence;
  if (tc.enabled && !(tc.min_reference_speed_m_s > 0.0))
    throw std::invalid_argument("WindModel: turbulence min_reference_speed_m_s must be positive");

  // the wind-aligned frame: u along the mean horizontal wind
  const Vec3& mean = config_.mean_ned_m_s;
  const double horizontal = std::hypot(mean.x(), mean.y());
  const double psi = horizontal > 1e-9 ? std::atan2(mean.y(), mean.x()) : 0.0;
  // clang-format off
  r_ned_wind_ << std::cos(psi), -std::sin(psi), 0.0,
                 std::sin(psi), std::cos(psi), 0.0,
                 0.0, 0.0, 1.0;
  // clang-format on
  w20_m_s_ = tc.wind_speed_20ft_m_s >= 0.0 ? tc.wind_speed_20ft_m_s : horizontal;
  reference_speed_m_s_ = std::max(horizontal, tc.min_reference_speed_m_s);

  // turbulence starts from its stationary distribution (unit-sigma states)
  if (tc.enabled) {
    Rng& r = turbulence_rng_;
    const double l11 = std::sqrt(0.5), l21 = 0.25 / l11, l22 = std::sqrt(0.25 - l21 * l21);
    u_ = r.gaussian();
    const double a = r.gaussian(), b = r.gaussian();
    v1_ = l11 * a;
    v2_ = l21 * a + l22 * b;
    const double c = r.gaussian(), d = r.gaussian();
    w1_ = l11 * c;
    w2_ = l21 * c + l22 * d;
  }
}

WindModel::Discrete WindModel::discretise(double dt_s, double time_constant_s) {
  Discrete d;
  const double a = dt_s / time_constant_s;
  const double e = std::exp(-a);
  d.phi_u = e;
  d.gain_u = std::sqrt(-std::expm1(-2.0 * a));
  d.phi = e;
  d.phi_a = a * e;
  // covariance of one step's noise for unit sigma (see header), then its Cholesky factor
  const double q11 = -std::expm1(-2.0 * a) / 2.0;
  const double q12 = moment_e2s(1, a);
  const double q22 = moment_e2s(2, a);
  d.l11 = std::sqrt(q11);
  d.l21 = d.l11 > 0.0 ? q12 / d.l11 : 0.0;
  d.l22 = std::sqrt(std::max(0.0, q22 - d.l21 * d.l21));
  return d;
}

void WindModel::update_scales(double height_agl_m) {
  dryden_ = dryden_low_altitude(height_agl_m, w20_m_s_);
  scales_height_m_ = height_agl_m;
  cached_dt_s_ = -1.0;  // coefficients must be recomputed
}

void WindModel::step_turbulence(double dt_s) {
  if (dt_s != cached_dt_s_) {
    const double v = reference_speed_m_s_;
    disc_u_ = discretise(dt_s, dryden_.length_u_m / v);
    disc_v_ = discretise(dt_s, dryden_.length_v_m / v);
    disc_w_ = discretise(dt_s, dryden_.length_w_m / v);
    cached_dt_s_ = dt_s;
  }
  Rng& r = turbulence_rng_;
  // u: first-order Gauss-Markov
  u_ = disc_u_.phi_u * u_ + disc_u_.gain_u * r.gaussian();
  // v, w: two-state filter (1 + sqrt3 T s) / (1 + T s)^2
  auto step2 = [&r](const Discrete& d, double& s1, double& s2) {
    const double n1 = r.gaussian(), n2 = r.gaussian();
    const double s1_new = d.phi * s1 + d.l11 * n1;
    const double s2_new = d.phi_a * s1 + d.phi * s2 + d.l21 * n1 + d.l22 * n2;
    s1 = s1_new;
    s2 = s2_new;
  };
  step2(disc_v_, v1_, v2_);
  step2(disc_w_, w1_, w2_);
  uvw_m_s_ = Vec3(dryden_.sigma_u_m_s * u_, dryden_.sigma_v_m_s * (kSqrt3 * v1_ + (1.0 - kSqrt3) * v2_),
                  dryden_.sigma_w_m_s * (kSqrt3 * w1_ + (1.0 - kSqrt3) * w2_));
  turbulence_ned_m_s_ = r_ned_wind_ * uvw_m_s_;
}

void WindModel::step_gusts(double t_s) {
  const GustConfig& g = config_.gust;
  // the active gust ends; the next one may start
  if (gust_start_s_ >= 0.0 && t_s > gust_start_s_ + g.duration_s) {
    gust_start_s_ = -1.0;
    gust_ned_m_s_.setZero();
  }
  if (gust_start_s_ < 0.0 && t_s >= next_gust_start_s_) {
    gust_start_s_ = next_gust_start_s_;
    const double azimuth = gust_rng_.uniform(0.0, 2.0 * kPi);
    const double up_down = gust_rng_.uniform() < 0.5 ? -1.0 : 1.0;
    gust_peak_ned_m_s_ = g.amplitude_m_s * Vec3(std::cos(azimuth), std::sin(azimuth), up_down * g.vertical_fraction);
    next_gust_start_s_ = gust_start_s_ + g.duration_s - g.mean_interval_s * std::log(1.0 - gust_rng_.uniform());
  }
  if (gust_start_s_ >= 0.0) {
    const double phase = (t_s - gust_start_s_) / g.duration_s;
    gust_ned_m_s_ = gust_peak_ned_m_s_ * (0.5 * (1.0 - std::cos(2.0 * kPi * phase)));
  }
}

void WindModel::command_gust(TimeNs start_ns, const Vec3& peak_ned_m_s, double duration_s) {
  if (!(duration_s > 0.0)) throw std::invalid_argument("command_gust: duration must be > 0 s");
  commanded_start_ns_ = start_ns;
  commanded_duration_s_ = duration_s;
  commanded_peak_ned_m_s_ = peak_ned_m_s;
}

void WindModel::advance(TimeNs t_ns, double height_agl_m) {
  if (!started_) {
    started_ = true;
    last_t_ns_ = t_ns;
    const double t_s = ns_to_s(t_ns);
    if (config_.gust.enabled)
      next_gust_start_s_ = t_s - config_.gust.mean_interval_s * std::log(1.0 - gust_rng_.uniform());
    if (config_.turbulence.enabled) {
      update_scales(height_agl_m);
      uvw_m_s_ = Vec3(dryden_.sigma_u_m_s * u_, dryden_.sigma_v_m_s * (kSqrt3 * v1_ + (1.0 - kSqrt3) * v2_),
                      dryden_.sigma_w_m_s * (kSqrt3 * w1_ + (1.0 - kSqrt3) * w2_));
      turbulence_ned_m_s_ = r_ned_wind_ * uvw_m_s_;
    }
    return;
  }
  if (t_ns <= last_t_ns_) return;
  if (commanded_start_ns_ >= 0 && t_ns >= commanded_start_ns_) {
    const double phase = ns_to_s(t_ns - commanded_start_ns_) / commanded_duration_s_;
    if (phase >= 1.0) {
      commanded_start_ns_ = -1;
      commanded_ned_m_s_.setZero();
    } else {
      commanded_ned_m_s_ = commanded_peak_ned_m_s_ * (0.5 * (1.0 - std::cos(2.0 * kPi * phase)));
    }
  }
  const double dt_s = ns_to_s(t_ns - last_t_ns_);
  last_t_ns_ = t_ns;
  if (config_.gust.enabled) step_gusts(ns_to_s(t_ns));
  if (config_.turbulence.enabled) {
    if (std::abs(height_agl_m - scales_height_m_) > kRescaleHeightStepM) update_scales(height_agl_m);
    step_turbulence(dt_s);
  }
}

}  // namespace hilsim::sim
