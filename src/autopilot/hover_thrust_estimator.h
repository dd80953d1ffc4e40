#pragma once
// HoverThrustEstimator: the collective thrust (normalised, MPC_THR_HOVER's
// scale) that holds the vehicle in a hover, learnt in flight from the
// thrust it commands and the vertical acceleration that follows — a
// one-state Kalman filter in the manner of PX4's mc_hover_thrust_estimator.
//
// Model (NED, a_z positive down): a_z = g (1 - T_z / h), where T_z is the
// commanded thrust's vertical part (thrust times the cosine of the tilt) and
// h the hover thrust. Random-walk process noise HTE_HT_NOISE; measurement
// Jacobian dh(a_z)/dh = g T_z / h^2; innovations beyond HTE_ACC_GATE sigma
// are rejected; the acceleration noise is learnt from the innovations (the
// vibration level differs between airframes and with the wind). The estimate
// is kept within MPC_THR_HOVER +/- HTE_THR_RANGE.
//
// Units: SI; thrust normalised to [0, 1]. Allocates nothing.
// Thread safety: none.

namespace hilsim::autopilot {

struct HoverThrustEstimatorParams {
  double hover_thrust = 0.5;  // MPC_THR_HOVER: the start and the centre of the range
  double range = 0.2;  // HTE_THR_RANGE
  double process_noise = 0.0036;  // HTE_HT_NOISE (1/sqrt(s))
  double initial_error = 0.1;  // HTE_HT_ERR_INIT (1 sigma)
  double gate_sigma = 3.0;  // HTE_ACC_GATE
  double max_vertical_speed_m_s = 2.0;  // HTE_VZ_THR: no update faster than this
  double max_horizontal_speed_m_s = 10.0;  // HTE_VXY_THR
  double initial_accel_noise_m_s2 = 2.0;  // before the noise is learnt
  double noise_time_constant_s = 2.0;  // of the learnt acceleration noise
};

class HoverThrustEstimator {
 public:
  explicit HoverThrustEstimator(const HoverThrustEstimatorParams& params = {});

  // new parameters; the estimate restarts from params.hover_thrust only when
  // that changed (a user setting MPC_THR_HOVER)
  void set_params(const HoverThrustEstimatorParams& params);
  void reset();

  // one control cycle in the air: vertical thrust T_z (normalised), the
  // measured NED vertical acceleration (m/s^2), the velocity (m/s) and dt (s);
  // returns true when the measurement was fused
  bool update(double vertical_thrust, double a_down_m_s2, double v_down_m_s, double v_horizontal_m_s, double dt_s,
              double gravity_m_s2 = 9.80665);

  double hover_thrust() const { return h_; }
  double stddev() const;
  // small enough to use (1 sigma below a quarter of the initial error)
  bool valid() const;
  double accel_noise_m_s2() const;
  double last_innovation_m_s2() const { return innovation_; }
  int rejected() const { return rejected_; }

 private:
  HoverThrustEstimatorParams params_;
  double h_ = 0.5;
  double p_ = 0.01;
  double accel_var_ = 4.0;
  double innovation_ = 0.0;
  int rejected_ = 0;
};

}  // namespace hilsim::autopilot
