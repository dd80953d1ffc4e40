#include "sim/c_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "math/rotation.h"
#include "sim/multirotor.h"

#ifndef HILSIM_C_QUADROTOR_SO
#error "HILSIM_C_QUADROTOR_SO must name the example C model library (set by models/CMakeLists.txt)"
#endif

namespace hilsim::sim {
namespace {

const std::string kLibrary = HILSIM_C_QUADROTOR_SO;

// the built-in multirotor with the C model's equations: x500 numbers, no
// rotor drag, linear body drag only, no contact points (the flight stays airborne)
MultirotorParams matching_params(double linear_drag) {
  MultirotorParams p;
  p.body.mass_kg = 2.064;
  p.body.inertia_body_kg_m2 = Vec3(0.02167, 0.02167, 0.04).asDiagonal();
  p.motor.thrust_coefficient_n_s2 = 8.54858e-6;
  p.motor.moment_coefficient_m = 0.016;
  p.motor.omega_min_rad_s = 150;
  p.motor.omega_max_rad_s = 1000;
  p.motor.time_constant_up_s = 0.0125;
  p.motor.time_constant_down_s = 0.025;
  p.motor.rotor_drag_coefficient = 0.0;
  p.drag.linear_n_s_m = Vec3::Constant(linear_drag);
  const double a = 0.174;
  p.rotors = {{Vec3(a, a, 0), Vec3(0, 0, -1), RotorParams::kSpinCcw},
              {Vec3(-a, -a, 0), Vec3(0, 0, -1), RotorParams::kSpinCcw},
              {Vec3(a, -a, 0), Vec3(0, 0, -1), RotorParams::kSpinCw},
              {Vec3(-a, a, 0), Vec3(0, 0, -1), RotorParams::kSpinCw}};
  return p;
}

TEST(CModel, LoadsAndDescribesItself) {
  CModel m(kLibrary);
  EXPECT_EQ(m.name(), "c_quadrotor");
  EXPECT_EQ(m.actuator_count(), 4);
  EXPECT_DOUBLE_EQ(m.sample_time_s(), 0.001);
  EXPECT_DOUBLE_EQ(m.ground_clearance_m(), 0.2);
  EXPECT_EQ(m.substeps_for(0.004), 4);
  EXPECT_EQ(m.substeps_for(0.001), 1);
  EXPECT_THROW(m.substeps_for(0.0025), std::invalid_argument);
  EXPECT_THROW(m.substeps_for(0.0005), std::invalid_argument);
  EXPECT_THROW(m.step(ActuatorInput{}, {}, {}, 0.0015), std::invalid_argument);
}

TEST(CModel, FreeFallWhenDisarmed) {
  CModel m(kLibrary);
  RigidBodyState s;
  s.p_ned_m = Vec3(0, 0, -50);
  m.reset(s);
  for (int i = 0; i < 250; ++i) m.step(ActuatorInput{}, {}, {}, 0.004);
  EXPECT_NEAR(m.sample().state.p_ned_m.z(), -50 + 0.5 * kStandardGravity, 1e-9);
  EXPECT_NEAR(m.sample().a_ned_m_s2.z(), kStandardGravity, 1e-12);
  EXPECT_FALSE(m.sample().on_ground);
}

TEST(CModel, InstancesAreIndependent) {
  CModel a(kLibrary), b(kLibrary);
  RigidBodyState s;
  s.p_ned_m = Vec3(0, 0, -50);
  a.reset(s);
  b.reset(s);
  ActuatorInput full;
  full.armed = true;
  for (int k = 0; k < 4; ++k) full.controls[static_cast<std::size_t>(k)] = 1.0;
  for (int i = 0; i < 100; ++i) {
    a.step(full, {}, {}, 0.004);
    b.step(ActuatorInput{}, {}, {}, 0.004);
  }
  EXPECT_LT(a.sample().state.v_ned_m_s.z(), 0.0);  // climbing
  EXPECT_GT(b.sample().state.v_ned_m_s.z(), 0.0);  // falling
}

TEST(CModel, RestsOnTheGround) {
  CModel m(kLibrary);
  RigidBodyState s;
  s.p_ned_m = Vec3(0, 0, -0.5);
  m.reset(s);
  for (int i = 0; i < 250; ++i) m.step(ActuatorInput{}, {}, {}, 0.004);
  EXPECT_TRUE(m.sample().on_ground);
  EXPECT_NEAR(m.sample().state.p_ned_m.z(), -0.2, 1e-12);
  EXPECT_NEAR(m.sample().a_ned_m_s2.norm(), 0.0, 1e-12);
}

TEST(CModel, FliesLikeTheBuiltInMultirotorWithTheSameParameters) {
  const double drag = 0.3;
  CModel c(kLibrary, {{"linear_drag_n_s_m", drag}});
  Multirotor builtin(matching_params(drag));
  RigidBodyState s;
  s.p_ned_m = Vec3(0, 0, -20);
  c.reset(s);
  builtin.reset(s);

  const MultirotorParams p = matching_params(drag);
  const double w_hover = std::sqrt(p.body.mass_kg * kStandardGravity / (4 * p.motor.thrust_coefficient_n_s2));
  const double u_hover = (w_hover - 150.0) / 850.0;
  EnvironmentSample env;
  env.wind_ned_m_s = Vec3(1.0, -0.5, 0.0);
  double max_dp = 0, max_dq = 0;
  for (int i = 0; i < 1000; ++i) {  // 4 s at 250 Hz
    const double t = i * 0.004;
    // spin up and hover, a short yaw pulse, then a roll doublet: right, left, level
    const double yaw = t >= 0.5 && t < 0.8 ? 0.01 : 0.0;
    double roll = 0.0;
    if (t >= 1.5 && t < 1.8)
      roll = 0.01;
    else if (t >= 1.8 && t < 2.1)
      roll = -0.01;
    ActuatorInput in;
    in.armed = true;
    // roll right: left motors (M2 rear-left, M3 front-left) up, right motors down
    // yaw right: CCW motors (M1, M2) up, CW motors down
    in.controls[0] = u_hover - roll + yaw;
    in.controls[1] = u_hover + roll + yaw;
    in.controls[2] = u_hover + roll - yaw;
    in.controls[3] = u_hover - roll - yaw;
    c.step(in, env, {}, 0.004);
    builtin.step(in, env, {}, 0.004);
    max_dp = std::max(max_dp, (c.sample().state.p_ned_m - builtin.sample().state.p_ned_m).norm());
    max_dq = std::max(max_dq, c.sample().state.q_ned_body.angularDistance(builtin.sample().state.q_ned_body));
  }
  // the doublet really moved the vehicle, the same way in both
  const EulerAngles e = euler_from_quat(builtin.sample().state.q_ned_body);
  EXPECT_GT(e.roll_rad, 0.1);  // about 18 degrees right after the open-loop doublet
  EXPECT_GT(e.yaw_rad, 0.05);
  EXPECT_GT((builtin.sample().state.p_ned_m - s.p_ned_m).norm(), 0.5);
  EXPECT_LT(max_dp, 0.03);
  EXPECT_LT(max_dq * kRadToDeg, 0.5);
  EXPECT_LT((c.sample().a_ned_m_s2 - builtin.sample().a_ned_m_s2).norm(), 0.05);
}

TEST(CModel, ClearErrorsForBadLibraries) {
  auto message = [](const std::string& path, const std::vector<std::pair<std::string, double>>& params = {}) {
    try {
      CModel m(path, params);
    } catch (const CModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string msg = message("/nonexistent/libmodel.so");
  EXPECT_NE(msg.find("/nonexistent/libmodel.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot load"), std::string::npos) << msg;
  // a real library that is not a model
  msg = message("libm.so.6");
  EXPECT_NE(msg.find("missing required symbol 'hilsim_model_info'"), std::string::npos) << msg;
  msg = message(HILSIM_C_QUADROTOR_BAD_ABI_SO);
  EXPECT_NE(msg.find("ABI version 99"), std::string::npos) << msg;
  msg = message(kLibrary, {{"no_such_parameter", 1.0}});
  EXPECT_NE(msg.find("no_such_parameter"), std::string::npos) << msg;
  msg = message(kLibrary, {{"mass_kg", -1.0}});
  EXPECT_NE(msg.find("mass_kg"), std::string::npos) << msg;
}

}  // namespace
}  // namespace hilsim::sim
