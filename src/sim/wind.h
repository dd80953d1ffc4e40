#pragma once
// Wind at the vehicle: a constant mean (NED), discrete 1-cosine gusts that
// start at seeded random times, and Dryden turbulence (MIL-F-8785C,
// low-altitude model).
//
// Gusts: starts form a Poisson process with the configured mean interval;
// each gust blows along a random horizontal azimuth (plus an optional
// vertical part) as v(t) = A/2 * (1 - cos(2 pi (t - t0) / D)) for t in
// [t0, t0 + D]: it rises to A at mid-gust and dies away.
//
// Turbulence (MIL-F-8785C, h in feet, clamped to [10, 1000] ft):
//   sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
//   L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2
// with W20 the wind speed at 20 ft. The spectra become shaping filters in time
// through the speed V at which the frozen field passes the vehicle (here the
// mean wind speed, floored at min_reference_speed_m_s, since the environment
// does not know the vehicle's velocity), T = L / V:
//   H_u(s) = sigma_u sqrt(2 T) / (1 + T s)
//   H_v(s) = sigma_v sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2   (same for w)
// driven by unit white noise and discretised exactly (zero-order hold of the
// state transition, noise covariance integrated in closed form), so each
// component's variance is sigma^2 at any step size. u is along the mean
// horizontal wind (north when there is none), v to its right, w down.
//
// Time: advance(t) steps the gust schedule and filters from the last time to
// t; a time at or before the last one changes nothing. The first call only
// sets the start time (turbulence starts from a draw of its stationary
// distribution).
//
// Thread safety: none; one WindModel per owner.

#include <cstdint>

#include "common/time.h"
#include "math/random.h"
#include "math/types.h"

namespace hilsim::sim {

struct GustConfig {
  bool enabled = false;
  double amplitude_m_s = 3.0;  // peak gust speed A
  double duration_s = 2.0;  // D, start to end of one gust
  double mean_interval_s = 20.0;  // mean time between gust starts
  double vertical_fraction = 0.0;  // vertical part, as a fraction of A (random sign)
};

struct TurbulenceConfig {
  bool enabled = false;
  // wind speed at 20 ft (6.1 m); negative: use the mean horizontal wind speed
  double wind_speed_20ft_m_s = -1.0;
  double min_reference_speed_m_s = 1.0;
};

struct WindConfig {
  Vec3 mean_ned_m_s = Vec3::Zero();  // velocity of the air (the direction it blows towards)
  GustConfig gust;
  TurbulenceConfig turbulence;
};

// Dryden intensities (m/s) and scale lengths (m) at one height.
struct DrydenParameters {
  double sigma_u_m_s = 0.0, sigma_v_m_s = 0.0, sigma_w_m_s = 0.0;
  double length_u_m = 0.0, length_v_m = 0.0, length_w_m = 0.0;
};
DrydenParameters dryden_low_altitude(double height_agl_m, double wind_speed_20ft_m_s);

class WindModel {
 public:
  WindModel(const WindConfig& config, std::uint64_t seed);

  // steps gusts and turbulence to t_ns; height above ground sets the Dryden scales
  void advance(TimeNs t_ns, double height_agl_m);

  Vec3 wind_ned_m_s() const {
    return config_.mean_ned_m_s + shift_ned_m_s_ + gust_ned_m_s_ + commanded_ned_m_s_ + turbulence_ned_m_s_;
  }
  // a step in the steady wind (fault injection: wind shear, a front coming
  // through) added to the configured mean from now on; zero: none
  void set_wind_shift(const Vec3& shift_ned_m_s) { shift_ned_m_s_ = shift_ned_m_s; }
  const Vec3& wind_shift_ned_m_s() const { return shift_ned_m_s_; }
  // one 1-cosine gust on request (fault injection, scripts): peak `peak_ned_m_s`
  // at mid-gust, from sim time `start_ns` for `duration_s`; on top of the
  // random gusts, whether those are enabled or not; a new one replaces it
  void command_gust(TimeNs start_ns, const Vec3& peak_ned_m_s, double duration_s);
  const Vec3& commanded_gust_ned_m_s() const { return commanded_ned_m_s_; }
  const Vec3& gust_ned_m_s() const { return gust_ned_m_s_; }
  const Vec3& turbulence_ned_m_s() const { return turbulence_ned_m_s_; }
  // u, v, w in the wind-aligned frame
  const Vec3& turbulence_uvw_m_s() const { return uvw_m_s_; }
  const DrydenParameters& dryden() const { return dryden_; }
  const WindConfig& config() const { return config_; }

 private:
  // exact discrete filter coefficients for one step of dt at the present scales
  struct Discrete {
    double phi_u = 0, gain_u = 0;  // first order (u)
    double phi = 0, phi_a = 0;  // second order: e^{-a}, a e^{-a}
    double l11 = 0, l21 = 0, l22 = 0;  // Cholesky factor of the step covariance / sigma^2
  };
  static Discrete discretise(double dt_s, double time_constant_s);
  void update_scales(double height_agl_m);
  void step_turbulence(double dt_s);
  void step_gusts(double t_s);

  WindConfig config_;
  Rng gust_rng_;
  Rng turbulence_rng_;
  bool started_ = false;
  TimeNs last_t_ns_ = 0;

  // gusts
  double next_gust_start_s_ = 0.0;
  double gust_start_s_ = -1.0;
  Vec3 gust_peak_ned_m_s_ = Vec3::Zero();
  Vec3 gust_ned_m_s_ = Vec3::Zero();
  // the commanded gust
  TimeNs commanded_start_ns_ = -1;
  double commanded_duration_s_ = 0.0;
  Vec3 commanded_peak_ned_m_s_ = Vec3::Zero();
  Vec3 commanded_ned_m_s_ = Vec3::Zero();
  Vec3 shift_ned_m_s_ = Vec3::Zero();

  // turbulence
  double reference_speed_m_s_ = 1.0;
  double w20_m_s_ = 0.0;
  Mat3 r_ned_wind_ = Mat3::Identity();
  double scales_height_m_ = -1e9;
  DrydenParameters dryden_;
  double cached_dt_s_ = -1.0;
  Discrete disc_u_, disc_v_, disc_w_;
  double u_ = 0.0;  // u state (m/s)
  double v1_ = 0.0, v2_ = 0.0;  // v filter states, unit-sigma
  double w1_ = 0.0, w2_ = 0.0;  // w filter states, unit-sigma
  Vec3 uvw_m_s_ = Vec3::Zero();
  Vec3 turbulence_ned_m_s_ = Vec3::Zero();
};

}  // namespace hilsim::sim
