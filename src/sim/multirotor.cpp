#include "sim/multirotor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace hilsim::sim {
namespace {

void require(bool ok, const std::string& name, const std::string& what) {
  if (!ok) throw std::invalid_argument("multirotor '" + name + "': " + what);
}

bool positive(double v) { return v > 0.0 && std::isfinite(v); }
bool non_negative(double v) { return v >= 0.0 && std::isfinite(v); }

}  // namespace

Multirotor::Multirotor(MultirotorParams params)
    : params_(std::move(params)), body_(params_.body), contact_(params_.ground_contact) {
  const std::string& n = params_.name;
  const int count = static_cast<int>(params_.rotors.size());
  require(
      count >= 1 && count <= MultirotorParams::kMaxRotors, n,
      "rotor count must be in [1, " + std::to_string(MultirotorParams::kMaxRotors) + "], got " + std::to_string(count));
  const MotorParams& m = params_.motor;
  require(positive(m.thrust_coefficient_n_s2), n, "motor.thrust_coefficient_n_s2 must be positive");
  require(non_negative(m.moment_coefficient_m), n, "motor.moment_coefficient_m must be >= 0");
  require(non_negative(m.omega_min_rad_s), n, "motor.omega_min_rad_s must be >= 0");
  require(positive(m.omega_max_rad_s) && m.omega_max_rad_s > m.omega_min_rad_s, n,
          "motor.omega_max_rad_s must exceed omega_min_rad_s");
  require(positive(m.time_constant_up_s) && positive(m.time_constant_down_s), n,
          "motor time constants must be positive");
  require(non_negative(m.rotor_drag_coefficient), n, "motor.rotor_drag_coefficient must be >= 0");
  require(positive(params_.reference_density_kg_m3), n, "reference_density_kg_m3 must be positive");
  const BodyDragParams& d = params_.drag;
  require(d.linear_n_s_m.allFinite() && d.linear_n_s_m.minCoeff() >= 0 && d.quadratic_n_s2_m2.allFinite() &&
              d.quadratic_n_s2_m2.minCoeff() >= 0 && d.angular_n_m_s_rad.allFinite() &&
              d.angular_n_m_s_rad.minCoeff() >= 0,
          n, "drag coefficients must be finite and >= 0");
  if (params_.battery.enabled) {
    const BatteryParams& b = params_.battery;
    require(positive(b.voltage_full_v) && positive(b.voltage_nominal_v) && positive(b.voltage_empty_v) &&
                b.voltage_empty_v < b.voltage_full_v,
            n, "battery voltages must be positive with voltage_empty_v < voltage_full_v");
    require(non_negative(b.voltage_drop_v_per_ah) && non_negative(b.internal_resistance_ohm) &&
                non_negative(b.idle_current_a) && b.efficiency > 0 && b.efficiency <= 1,
            n, "battery coefficients out of range (efficiency in (0, 1], others >= 0)");
  }

  // per-rotor constants: unit axis and the torque each newton of thrust makes
  rotor_count_ = count;
  all_axes_up_ = true;
  for (int i = 0; i < count; ++i) {
    const RotorParams& r = params_.rotors[static_cast<std::size_t>(i)];
    const std::string which = "rotors[" + std::to_string(i) + "]";
    require(r.position_body_m.allFinite(), n, which + ".position_body_m must be finite");
    require(r.axis_body.allFinite() && r.axis_body.norm() > 1e-6, n, which + ".axis_body must be non-zero");
    require(r.spin == RotorParams::kSpinCcw || r.spin == RotorParams::kSpinCw, n, which + ".spin must be +1 or -1");
    RotorConst& c = rotor_[static_cast<std::size_t>(i)];
    c.position_body_m = r.position_body_m;
    c.axis_body = r.axis_body.normalized();
    c.torque_per_thrust_m =
        c.position_body_m.cross(c.axis_body) - static_cast<double>(r.spin) * m.moment_coefficient_m * c.axis_body;
    all_axes_up_ = all_axes_up_ && c.axis_body == Vec3(0, 0, -1);
  }
  contact_rate_s_ =
      params_.ground_contact.points_body_m.empty()
          ? 0.0
          : contact_.resting_damping_rate_s(params_.body.mass_kg, params_.body.inertia_body_kg_m2, kStandardGravity);
  reset(RigidBodyState{});
}

double Multirotor::commanded_omega_rad_s(double u, bool armed) const {
  if (!armed) return 0.0;
  if (!std::isfinite(u)) u = 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const MotorParams& m = params_.motor;
  if (m.thrust_model_factor >= 0.0) {
    const double f = m.thrust_model_factor;
    return std::max(m.omega_min_rad_s, m.omega_max_rad_s * std::sqrt((1.0 - f) * u + f * u * u));
  }
  return m.omega_min_rad_s + (m.omega_max_rad_s - m.omega_min_rad_s) * u;
}

Wrench Multirotor::wrench(const RigidBodyState& x, const std::array<double, MultirotorParams::kMaxRotors>& omega,
                          const EnvironmentSample& env, const ExternalWrench& external,
                          GroundContactResult* contact_out) const {
  const Mat3 R = x.q_ned_body.toRotationMatrix();
  const Vec3 v_air_body = R.transpose() * (x.v_ned_m_s - env.wind_ned_m_s);
  const Vec3& om = x.omega_body_rad_s;
  const double sigma = env.air_density_kg_m3 / params_.reference_density_kg_m3;
  const double k_f = params_.motor.thrust_coefficient_n_s2 * sigma;
  const double c_rd = params_.motor.rotor_drag_coefficient * sigma;

  // rotors: thrust, reaction torque and rotor drag
  Vec3 f_body = Vec3::Zero();
  Vec3 tau_body = Vec3::Zero();
  if (all_axes_up_) {
    // the usual flat frame (every axis -z): the same sums with the zeros dropped
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    for (int i = 0; i < rotor_count_; ++i) {
      const RotorConst& r = rotor_[static_cast<std::size_t>(i)];
      const double w = omega[static_cast<std::size_t>(i)];
      const double thrust = k_f * w * w;
      fz -= thrust;
      tx += thrust * r.torque_per_thrust_m.x();
      ty += thrust * r.torque_per_thrust_m.y();
      tz += thrust * r.torque_per_thrust_m.z();
      // in-plane airspeed at the rotor: (v_air + ω × r) without its z part
      const double rx = r.position_body_m.x(), ry = r.position_body_m.y(), rz = r.position_body_m.z();
      const double vx = v_air_body.x() + om.y() * rz - om.z() * ry;
      const double vy = v_air_body.y() + om.z() * rx - om.x() * rz;
      const double dx = -c_rd * w * vx, dy = -c_rd * w * vy;
      fx += dx;
      fy += dy;
      tx -= rz * dy;
      ty += rz * dx;
      tz += rx * dy - ry * dx;
    }
    f_body = Vec3(fx, fy, fz);
    tau_body = Vec3(tx, ty, tz);
  }
  for (int i = 0; i < (all_axes_up_ ? 0 : rotor_count_); ++i) {
    const RotorConst& r = rotor_[static_cast<std::size_t>(i)];
    const double w = omega[static_cast<std::size_t>(i)];
    const double thrust = k_f * w * w;
    f_body += thrust * r.axis_body;
    tau_body += thrust * r.torque_per_thrust_m;
    if (c_rd > 0.0) {
      const Vec3 v_rotor = v_air_body + om.cross(r.position_body_m);
      const Vec3 v_perp = v_rotor - r.axis_body.dot(v_rotor) * r.axis_body;
      const Vec3 f_drag = -c_rd * w * v_perp;
      f_body += f_drag;
      tau_body += r.position_body_m.cross(f_drag);
    }
  }

  // body drag against the air-relative velocity, and rotational damping
  const BodyDragParams& d = params_.drag;
  f_body -= sigma * (d.linear_n_s_m.cwiseProduct(v_air_body) +
                     d.quadratic_n_s2_m2.cwiseProduct(v_air_body.cwiseAbs()).cwiseProduct(v_air_body));
  tau_body -= sigma * d.angular_n_m_s_rad.cwiseProduct(om);

  Wrench w;
  w.force_ned_n = params_.body.mass_kg * env.gravity_ned_m_s2 + R * f_body + external.force_ned_n;
  w.torque_body_n_m = tau_body + external.torque_body_n_m;
  if (!params_.ground_contact.points_body_m.empty()) {
    const GroundContactResult c = contact_.evaluate(x, R, env.ground_z_ned_m);
    w.force_ned_n += c.force_ned_n;
    w.torque_body_n_m += c.torque_body_n_m;
    if (contact_out) *contact_out = c;
  } else if (contact_out) {
    *contact_out = GroundContactResult{};
  }
  return w;
}

bool Multirotor::set_actuator_failed(int channel, bool failed) {
  if (channel < 0 || channel >= rotor_count_) return false;
  const std::uint32_t bit = 1u << channel;
  failed_rotors_ = failed ? failed_rotors_ | bit : failed_rotors_ & ~bit;
  if (failed) state_.rotor_omega_rad_s[static_cast<std::size_t>(channel)] = 0.0;  // the prop is gone
  return true;
}

bool Multirotor::set_actuator_efficiency(int channel, double thrust_scale) {
  if (channel < 0 || channel >= rotor_count_ || !(thrust_scale >= 0.0 && thrust_scale <= 1.0)) return false;
  speed_factor_[static_cast<std::size_t>(channel)] = std::sqrt(thrust_scale);
  return true;
}

void Multirotor::reset(const RigidBodyState& initial) {
  failed_rotors_ = 0;
  speed_factor_.fill(1.0);
  state_ = MultirotorState{};
  state_.body = initial;
  state_.body.q_ned_body.normalize();
  state_.battery_voltage_v = params_.battery.voltage_full_v;
  refresh_sample(EnvironmentSample{}, ExternalWrench{});
}

void Multirotor::set_state(const MultirotorState& state) {
  state_ = state;
  state_.body.q_ned_body.normalize();
  refresh_sample(EnvironmentSample{}, ExternalWrench{});
}

void Multirotor::refresh_sample(const EnvironmentSample& env, const ExternalWrench& external) {
  GroundContactResult contact;
  const Wrench w = wrench(state_.body, state_.rotor_omega_rad_s, env, external, &contact);
  const RigidBodyDerivative d = body_.derivative(state_.body, w);
  sample_.state = state_.body;
  sample_.a_ned_m_s2 = d.a_ned_m_s2;
  sample_.angular_accel_body_rad_s2 = d.angular_accel_body_rad_s2;
  sample_.on_ground = contact.touching;
}

void Multirotor::step(const ActuatorInput& input, const EnvironmentSample& env, const ExternalWrench& external,
                      double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("multirotor '" + params_.name + "': step dt must be positive and finite");
  }
  const MotorParams& m = params_.motor;

  // exact motor-lag decay over half a step (and half a contact sub-step),
  // recomputed only when dt changes
  if (dt_s != lag_dt_s_) {
    lag_dt_s_ = dt_s;
    contact_substeps_ = std::clamp(static_cast<int>(std::ceil(dt_s * contact_rate_s_ / 1.5)), 1, 64);
    const double sub = dt_s / contact_substeps_;
    decay_up_half_ = std::exp(-0.5 * dt_s / m.time_constant_up_s);
    decay_down_half_ = std::exp(-0.5 * dt_s / m.time_constant_down_s);
    decay_up_sub_half_ = std::exp(-0.5 * sub / m.time_constant_up_s);
    decay_down_sub_half_ = std::exp(-0.5 * sub / m.time_constant_down_s);
  }

  // battery scales the speed commands by V / V_nominal
  const BatteryParams& b = params_.battery;
  const double speed_scale = b.enabled ? state_.battery_voltage_v / b.voltage_nominal_v : 1.0;
  std::array<double, MultirotorParams::kMaxRotors> omega_cmd{};
  for (int i = 0; i < rotor_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    omega_cmd[k] = (failed_rotors_ >> i) & 1u
                       ? 0.0
                       : speed_scale * speed_factor_[k] * commanded_omega_rad_s(input.controls[k], input.armed);
  }
  const Vec3 v_start_ned_m_s = state_.body.v_ned_m_s;

  // one integrator step of length h, the rotor speeds decaying towards their
  // commands by `up`/`down` over each half of it
  auto integrate = [&](double h, double up, double down) {
    std::array<double, MultirotorParams::kMaxRotors> omega_mid{};
    std::array<double, MultirotorParams::kMaxRotors> omega_end{};
    for (int i = 0; i < rotor_count_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double cmd = omega_cmd[k];
      const double w0 = state_.rotor_omega_rad_s[k];
      const double e = cmd > w0 ? up : down;
      omega_mid[k] = cmd + (w0 - cmd) * e;
      omega_end[k] = cmd + (w0 - cmd) * e * e;
    }
    const auto& omega_start = state_.rotor_omega_rad_s;
    state_.body = body_.step(state_.body, h, params_.integrator, [&](const RigidBodyState& x, StagePoint at) {
      const auto& omega = at == StagePoint::kStart ? omega_start : at == StagePoint::kMid ? omega_mid : omega_end;
      return wrench(x, omega, env, external);
    });
    state_.rotor_omega_rad_s = omega_end;
  };
  if (contact_substeps_ > 1 && contact_.may_touch(state_.body.p_ned_m.z(), env.ground_z_ned_m)) {
    const double sub = dt_s / contact_substeps_;
    for (int i = 0; i < contact_substeps_; ++i) integrate(sub, decay_up_sub_half_, decay_down_sub_half_);
  } else {
    integrate(dt_s, decay_up_half_, decay_down_half_);
  }
  const auto& omega_end = state_.rotor_omega_rad_s;

  // battery: charge drawn at the current of the last step, then the new current
  if (b.enabled) {
    state_.battery_used_ah += state_.battery_current_a * dt_s / 3600.0;
    const double v_oc =
        std::max(b.voltage_empty_v, b.voltage_full_v - b.voltage_drop_v_per_ah * state_.battery_used_ah);
    const double k_f = m.thrust_coefficient_n_s2 * env.air_density_kg_m3 / params_.reference_density_kg_m3;
    double shaft_power_w = 0.0;
    for (int i = 0; i < rotor_count_; ++i) {
      const double w = omega_end[static_cast<std::size_t>(i)];
      shaft_power_w += m.moment_coefficient_m * k_f * w * w * w;
    }
    const double v_prev = std::max(state_.battery_voltage_v, 1e-3);
    state_.battery_current_a = b.idle_current_a + shaft_power_w / (b.efficiency * v_prev);
    state_.battery_voltage_v = std::max(0.0, v_oc - b.internal_resistance_ohm * state_.battery_current_a);
  }

  refresh_sample(env, external);
  // the accelerometer integrates over the step (a real IMU reports delta
  // velocity): with a stiff ground contact the instantaneous end-of-step
  // acceleration chatters while the step average is what the body did
  sample_.a_ned_m_s2 = (state_.body.v_ned_m_s - v_start_ned_m_s) / dt_s;
}

}  // namespace hilsim::sim
