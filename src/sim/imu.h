#pragma once
// Simulated IMU: a 3-axis accelerometer and a 3-axis gyroscope in the body
// frame (FRD), as PX4 reads them from HIL_SENSOR.
//
// Inputs, every simulation step: specific force f = R_body_ned (a_ned - g_ned)
// (m/s^2; at rest on level ground f = (0, 0, -9.81)) and body rate (rad/s).
// Output, every `divisor` steps (rate_hz = sim rate / divisor): accel (m/s^2)
// and gyro (rad/s) with scale factor, bias (constant + turn-on + drift) and
// white noise (see sensor_noise.h), delayed by delay_samples outputs and
// clipped to the range (PX4 instance 0: +-16 g, +-2000 deg/s).
//
// average_substeps: the output is the mean of the inputs of the steps since
// the previous output (a real IMU low-pass filters / integrates between
// output samples), otherwise the input of the output step alone. The noise is
// added once per output at its own rate, so sigma = density * sqrt(rate_hz)
// either way.
//
// Defaults are the white-noise densities of PX4's Gazebo SITL IMU
// (iris/x500 models, ADIS16448-like), with turn-on biases off. The accel bias
// walks 4e-4 m/s^2/sqrt(s), not Gazebo's 0.006: Allan-variance fits of MEMS
// IMUs give 4e-5..4e-4, and PX4's EKF2 models 3e-3 (EKF2_ACC_B_NOISE). With
// 0.006 the bias outran EKF2's estimate and PX4's hold wandered 0.15 m
// (docs/fidelity.md).
// Thread safety: none; one Imu per vehicle, driven from the sim thread.

#include <cstdint>

#include "common/time.h"
#include "math/random.h"
#include "math/types.h"
#include "sim/sensor_noise.h"
#include "sim/vehicle_state.h"

namespace hilsim::sim {

struct ImuConfig {
  bool enabled = true;
  double rate_hz = 250.0;
  bool average_substeps = true;
  int delay_samples = 0;

  // accelerometer (m/s^2)
  NoiseModelConfig accel_noise{0.00186, 4e-4, 300.0, 0.0};
  Vec3 accel_constant_bias_m_s2 = Vec3::Zero();
  Vec3 accel_scale = Vec3::Ones();
  double accel_range_m_s2 = 16.0 * kStandardGravity;

  // gyroscope (rad/s)
  NoiseModelConfig gyro_noise{0.00018665, 3.8785e-05, 1000.0, 0.0};
  Vec3 gyro_constant_bias_rad_s = Vec3::Zero();
  Vec3 gyro_scale = Vec3::Ones();
  double gyro_range_rad_s = 2000.0 * kDegToRad;
};

struct ImuSample {
  TimeNs t_ns = 0;
  Vec3 accel_frd_m_s2 = Vec3(0.0, 0.0, -kStandardGravity);
  Vec3 gyro_frd_rad_s = Vec3::Zero();
};

// specific force in FRD from the kinematics and gravity
inline Vec3 specific_force_frd_m_s2(const KinematicSample& kin, const Vec3& gravity_ned_m_s2) {
  return kin.state.q_ned_body.conjugate() * (kin.a_ned_m_s2 - gravity_ned_m_s2);
}

class Imu {
 public:
  Imu(const ImuConfig& config, double sim_rate_hz, std::uint64_t seed);

  std::uint32_t divisor() const { return divisor_; }
  bool due(std::uint64_t step_index) const { return step_index % divisor_ == 0; }

  // one simulation step of truth; produces a sample and returns true when due
  bool update(std::uint64_t step_index, TimeNs t_ns, const Vec3& specific_force_frd_m_s2, const Vec3& omega_frd_rad_s);
  const ImuSample& sample() const { return sample_; }
  Vec3 accel_bias() const { return accel_noise_.bias(); }
  Vec3 gyro_bias() const { return gyro_noise_.bias(); }
  // fault injection: white noise times `scale`
  void set_noise_scale(double scale) {
    accel_noise_.set_white_scale(scale);
    gyro_noise_.set_white_scale(scale);
  }
  const ImuConfig& config() const { return config_; }

 private:
  ImuConfig config_;
  std::uint32_t divisor_;
  Rng rng_;
  NoiseChannel3 accel_noise_, gyro_noise_;
  DelayLine<ImuSample> delay_;
  Vec3 sum_f_ = Vec3::Zero(), sum_omega_ = Vec3::Zero();
  int sum_count_ = 0;
  ImuSample sample_;
};

}  // namespace hilsim::sim
