// Closed-loop flights: a simulated x500 (or hexa) with sensor noise, wind and
// turbulence, flown in process by the FlightController from its sensors
// alone; the assertions are on the vehicle's truth.
//
// The simulated GPS has a slowly wandering position error (Gauss-Markov,
// 0.2 m horizontally, 0.3 m vertically, 60 s): an autopilot cannot tell it from motion, so where a
// tolerance is about the autopilot's own accuracy the test allows for the
// part of that wander that happened during the measurement and says so.
#include "autopilot/flight_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "autopilot/estimator.h"
#include "autopilot/mission_executor.h"
#include "autopilot/test/flight_harness.h"
#include "math/rotation.h"
#include "sim/multirotor.h"

namespace hilsim::autopilot {
namespace {

using testing::FlightHarness;
using testing::FlightHarnessOptions;

FlightHarnessOptions windy(std::uint64_t seed = 7) {
  FlightHarnessOptions o;
  o.seed = seed + (std::getenv("HILSIM_FLIGHT_SEED_OFFSET") ? std::atoi(std::getenv("HILSIM_FLIGHT_SEED_OFFSET")) : 0);
  // 3 m/s mean wind towards the north-east, with Dryden turbulence
  o.wind_mean_ned_m_s = Vec3(3.0 / std::sqrt(2.0), 3.0 / std::sqrt(2.0), 0.0);
  o.turbulence = true;
  return o;
}

double horizontal(const Vec3& v) { return std::hypot(v.x(), v.y()); }

// arm, take off and wait for the hold that follows the takeoff
void takeoff_to(FlightHarness& h, double altitude_m) {
  ASSERT_TRUE(h.arm_when_ready(10.0));
  ASSERT_TRUE(h.fc().takeoff(altitude_m).accepted());
  ASSERT_TRUE(h.run_until([&] { return h.status().mode == FlightMode::kHold; }, 30.0)) << "takeoff did not finish";
}

bool landed_and_disarmed(FlightHarness& h) { return !h.status().armed && h.status().landed == LandedState::kOnGround; }

// a global (relative-altitude) waypoint at a truth NED point
MissionItem waypoint(FlightHarness& h, std::uint16_t command, const Vec3& p_ned_m, double rel_alt_m,
                     double acceptance_m = 0.0) {
  const geo::GeodeticPosition g = h.vehicle().environment().geodesy().geodetic_from_ned(p_ned_m);
  MissionItem item;
  item.command = command;
  item.frame = mav_frame::kGlobalRelativeAltInt;
  item.lat_deg = g.lat_deg;
  item.lon_deg = g.lon_deg;
  item.alt_m = rel_alt_m;
  item.param2 = acceptance_m;
  return item;
}

// max 3D distance of the truth from where it was when the hold began, over `seconds`
double hold_error(FlightHarness& h, double seconds) {
  const Vec3 hold = h.truth_p();
  double max_error = 0.0;
  const double end = h.t_s() + seconds;
  while (h.t_s() < end) {
    h.step();
    max_error = std::max(max_error, (h.truth_p() - hold).norm());
  }
  return max_error;
}

// the hold accuracy of the autopilot itself: the GPS's slow wander is off
// (its white noise and every other sensor's noise and drift stay on)
TEST(FlightTest, TakeoffAndHoldTenMetresInWind) {
  FlightHarnessOptions o = windy();
  o.gps_wander = false;
  FlightHarness h(o);
  takeoff_to(h, 10.0);
  h.run_for(10.0);  // let the integrators take up the wind
  const Vec3 hold = h.truth_p();
  const double max_error = hold_error(h, 20.0);
  std::printf("[hover x500] 20 s in 3 m/s wind + turbulence: max 3D error %.3f m\n", max_error);
  EXPECT_LT(max_error, 0.3);
  // 10 m above the ground it took off from (the body sits 0.2 m above it on the ground)
  EXPECT_NEAR(-hold.z() - 0.2, 10.0, 0.3);
  EXPECT_TRUE(h.status().armed);
}

// the same with the GPS wander on: the vehicle follows what its receiver says
TEST(FlightTest, HoldFollowsTheGpsWander) {
  FlightHarness h(windy());
  takeoff_to(h, 10.0);
  h.run_for(10.0);
  const Vec3 gps0 = h.gps_error();
  const double max_error = hold_error(h, 20.0);
  const double wander = horizontal(h.gps_error() - gps0);
  std::printf("[hover x500, GPS wander on] max 3D error %.3f m (the receiver's error moved %.3f m)\n", max_error,
              wander);
  EXPECT_LT(max_error, 1.0);
}

void fly_square_mission(FlightHarness& h, bool judge_by_truth) {
  h.fc().parameters().set("RTL_RETURN_ALT", 10.0);
  const Vec3 start = h.truth_p();
  const Vec3 corners[4] = {Vec3(20, 0, 0), Vec3(20, 20, 0), Vec3(0, 20, 0), Vec3(0, 0, 0)};
  std::vector<MissionItem> items;
  items.push_back(waypoint(h, mav_cmd::kNavTakeoff, Vec3::Zero(), 10.0));
  for (const Vec3& c : corners) items.push_back(waypoint(h, mav_cmd::kNavWaypoint, c, 10.0, 0.25));
  MissionItem rtl;
  rtl.command = mav_cmd::kNavReturnToLaunch;
  rtl.frame = mav_frame::kMission;
  items.push_back(rtl);
  h.fc().set_mission(items);
  ASSERT_EQ(h.fc().mission().size(), 6u);
  ASSERT_TRUE(h.arm_when_ready(10.0));
  ASSERT_TRUE(h.fc().start_mission(0).accepted());
  ASSERT_TRUE(h.run_until([&] { return landed_and_disarmed(h); }, 150.0)) << "mission did not end landed";

  // every waypoint reached, in order, where it is
  std::vector<int> reached;
  for (const auto& e : h.events()) {
    if (e.event.kind != Event::kMissionItemReached) continue;
    reached.push_back(e.event.seq);
    if (e.event.seq >= 1 && e.event.seq <= 4) {
      const Vec3 c = corners[e.event.seq - 1];
      const double d = horizontal(e.truth_p_ned_m - c);
      const double dz = std::abs(-e.truth_p_ned_m.z() - 0.2 - 10.0);
      const double d_gps = horizontal(e.truth_p_ned_m + e.gps_error_ned_m - c);
      std::printf(
          "[mission] waypoint %d reached at %.2f m horizontally, %.2f m vertically from it; GPS-indicated %.2f m (GPS "
          "error there %.2f m)\n",
          e.event.seq, d, dz, d_gps, horizontal(e.gps_error_ned_m));
      if (judge_by_truth) {
        EXPECT_LT(std::hypot(d, dz), 1.0) << "waypoint " << e.event.seq;
      } else {
        // the receiver's error is the autopilot's error; judge it by what the GPS indicates
        EXPECT_LT(std::hypot(d_gps, dz), 1.0) << "waypoint " << e.event.seq;
        EXPECT_LT(std::hypot(d, dz), 1.0 + horizontal(e.gps_error_ned_m)) << "waypoint " << e.event.seq;
      }
    }
  }
  EXPECT_EQ(reached, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(h.status().mission_finished);
  EXPECT_GE(h.count_events(Event::kLanded), 1);
  EXPECT_GE(h.count_events(Event::kDisarmed), 1);
  const double home_error = horizontal(h.truth_p() - start);
  std::printf("[mission] landed %.2f m from the takeoff point\n", home_error);
  EXPECT_LT(home_error, 1.0);
}

TEST(FlightTest, SquareMissionThenReturnAndLand) {
  FlightHarnessOptions o = windy(11);
  o.gps_wander = false;
  FlightHarness h(o);
  fly_square_mission(h, true);
}

TEST(FlightTest, SquareMissionWithGpsWander) {
  FlightHarness h(windy(12));
  fly_square_mission(h, false);
}

// The mission a ground station flew through hilsim when the estimator lost
// its position 11-17 s after the start (scenarios/x500_px4_sitl.yaml's wind:
// 1.5 m/s N, 0.5 m/s E, Dryden turbulence at 2 m/s): takeoff to 10 m, three
// 15 m legs at 10 m, acceptance radius 1 m, land. Several seeds.
class GcsMissionInTurbulence : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(GcsMissionInTurbulence, FliesToTheEndWithoutLosingPosition) {
  FlightHarnessOptions o;
  o.seed = static_cast<std::uint64_t>(std::get<0>(GetParam()));
  const double idle_s = std::get<1>(GetParam());
  o.wind_mean_ned_m_s = Vec3(1.5, 0.5, 0.0);
  o.turbulence = true;
  o.turbulence_wind_speed_20ft_m_s = 2.0;
  FlightHarness h(o);
  const Vec3 legs[3] = {Vec3(15, 0, 0), Vec3(15, 15, 0), Vec3(0, 15, 0)};
  std::vector<MissionItem> items;
  items.push_back(waypoint(h, mav_cmd::kNavTakeoff, Vec3::Zero(), 10.0));
  for (const Vec3& c : legs) items.push_back(waypoint(h, mav_cmd::kNavWaypoint, c, 10.0, 1.0));
  MissionItem land = waypoint(h, mav_cmd::kNavLand, legs[2], 0.0);
  items.push_back(land);
  h.fc().set_mission(items);
  h.run_for(idle_s);  // a ground station that takes its time
  ASSERT_TRUE(h.arm_when_ready(10.0));
  ASSERT_TRUE(h.fc().start_mission(0).accepted());
  double lost_at = -1.0;
  h.set_hook([&](FlightHarness& hh) {
    if (lost_at < 0.0 && hh.status().armed && !hh.status().estimate.position_valid) lost_at = hh.t_s();
  });
  const bool ended = h.run_until([&] { return landed_and_disarmed(h); }, 120.0);
  EXPECT_LT(lost_at, 0.0) << "position estimate lost at t = " << lost_at << " s";
  ASSERT_TRUE(ended) << "mission did not end landed";
  EXPECT_TRUE(h.status().mission_finished);
  EXPECT_LT(horizontal(h.truth_p() - legs[2]), 1.5 + horizontal(h.gps_error()));
}

// A gyro bias step in flight (0.07 rad/s on pitch, the false rate the resting
// x500 once showed) must not cost the position: the estimator re-learns the
// bias, or resets to the GPS when its fusion keeps failing, and the mission
// goes on.
TEST(FlightTest, GyroBiasStepInFlightKeepsThePosition) {
  FlightHarnessOptions o = windy(21);
  FlightHarness h(o);
  takeoff_to(h, 10.0);
  h.run_for(3.0);
  h.gyro_fault_rad_s = Vec3(0.01, -0.07, 0.02);
  double lost_at = -1.0;
  h.set_hook([&](FlightHarness& hh) {
    if (lost_at < 0.0 && !hh.status().estimate.position_valid) lost_at = hh.t_s();
  });
  const Vec3 hold = h.truth_p();
  const Vec3 gps0 = h.gps_error();
  double max_error = 0.0, settled_error = 0.0;
  for (double start = h.t_s(), end = start + 30.0; h.t_s() < end;) {
    h.step();
    const double e = (h.truth_p() - hold).norm();
    max_error = std::max(max_error, e);
    if (h.t_s() > start + 20.0) settled_error = std::max(settled_error, e);
  }
  const Vec3 bg = h.fc().estimator().gyro_bias_rad_s();
  std::printf(
      "[gyro bias step] max 3D error %.2f m over 30 s, %.2f m in the last 10 s; bias estimate (%.3f, %.3f, %.3f) "
      "rad/s; GPS resets %llu\n",
      max_error, settled_error, bg.x(), bg.y(), bg.z(),
      static_cast<unsigned long long>(h.fc().estimator().counters().gps_resets));
  EXPECT_LT(lost_at, 0.0) << "position estimate lost at t = " << lost_at << " s";
  EXPECT_EQ(h.status().mode, FlightMode::kHold);
  // a 4 deg/s step tilts the vehicle before the bias is learned: a transient of
  // a few metres, then the hold is back
  EXPECT_LT(max_error, 8.0 + horizontal(h.gps_error() - gps0));
  EXPECT_LT(settled_error, 1.0 + horizontal(h.gps_error() - gps0));
  EXPECT_LT((bg - h.gyro_fault_rad_s).norm(), 0.01);
}

// A weak rotor in flight (70 % of its thrust: a chipped prop): the attitude
// loop trims it out, the hover throttle rises, and the hold stays.
TEST(FlightTest, WeakRotorInFlightKeepsTheHold) {
  FlightHarnessOptions o = windy(23);
  o.gps_wander = false;
  FlightHarness h(o);
  takeoff_to(h, 10.0);
  h.run_for(3.0);
  ASSERT_TRUE(h.vehicle().set_actuator_efficiency(0, 0.7));
  const Vec3 hold = h.truth_p();
  double max_error = 0.0, max_tilt_deg = 0.0;
  for (double end = h.t_s() + 20.0; h.t_s() < end;) {
    h.step();
    max_error = std::max(max_error, (h.truth_p() - hold).norm());
    const Vec3 up = h.vehicle().truth().state.q_ned_body * Vec3(0, 0, -1);
    max_tilt_deg = std::max(max_tilt_deg, std::acos(std::clamp(-up.z(), -1.0, 1.0)) / kDegToRad);
  }
  std::printf("[weak rotor] max 3D error %.2f m over 20 s, max tilt %.1f deg\n", max_error, max_tilt_deg);
  EXPECT_EQ(h.status().mode, FlightMode::kHold);
  EXPECT_LT(max_error, 2.0);
  EXPECT_LT(max_tilt_deg, 20.0);
}

// GPS lost in flight: the failsafe lands without a position, and the landing
// is still detected and the vehicle disarms.
TEST(FlightTest, GpsLossInFlightLandsAndDisarms) {
  FlightHarness h(windy(22));
  takeoff_to(h, 10.0);
  h.run_for(2.0);
  h.feed_gps = false;
  ASSERT_TRUE(h.run_until([&] { return landed_and_disarmed(h); }, 90.0)) << "no landing without a position";
  bool failsafe = false;
  for (const auto& e : h.events()) failsafe |= e.event.text == "Failsafe: no position estimate, landing";
  EXPECT_TRUE(failsafe);
  std::printf("[gps loss] landed and disarmed at t = %.1f s, %.1f m from where the GPS was lost\n", h.t_s(),
              horizontal(h.truth_p()));
}

// The autopilot flies what its airframe file describes; the simulated
// vehicle differs from it (heavier, more or less inertia, weaker props,
// slower motors). The hover thrust estimator learns the hover thrust and the
// hold and mission tolerances stay those of the matched vehicle.
struct MismatchCase {
  const char* name;
  testing::ModelMismatch mismatch;
};

class ModelMismatchTest : public ::testing::TestWithParam<MismatchCase> {};

testing::ModelMismatch mismatch_of(double mass, Vec3 inertia, double thrust, double tau) {
  testing::ModelMismatch m;
  m.mass_scale = mass;
  m.inertia_scale = inertia;
  m.thrust_coefficient_scale = thrust;
  m.motor_time_constant_scale = tau;
  return m;
}

INSTANTIATE_TEST_SUITE_P(
    Matrix, ModelMismatchTest,
    ::testing::Values(MismatchCase{"matched", mismatch_of(1.0, Vec3::Ones(), 1.0, 1.0)},
                      MismatchCase{"mass_plus_25pct", mismatch_of(1.25, Vec3::Ones(), 1.0, 1.0)},
                      MismatchCase{"inertia_plus_30pct", mismatch_of(1.0, Vec3::Constant(1.3), 1.0, 1.0)},
                      MismatchCase{"inertia_minus_30pct", mismatch_of(1.0, Vec3::Constant(0.7), 1.0, 1.0)},
                      MismatchCase{"thrust_coefficient_minus_15pct", mismatch_of(1.0, Vec3::Ones(), 0.85, 1.0)},
                      MismatchCase{"motor_time_constant_x2", mismatch_of(1.0, Vec3::Ones(), 1.0, 2.0)}),
    [](const ::testing::TestParamInfo<MismatchCase>& param_info) { return std::string(param_info.param.name); });

TEST_P(ModelMismatchTest, HoldsAndFliesTheSquare) {
  FlightHarnessOptions o = windy(31);
  o.gps_wander = false;
  o.mismatch = GetParam().mismatch;
  FlightHarness h(o);
  takeoff_to(h, 10.0);
  h.run_for(10.0);
  // the true hover thrust of the simulated vehicle (normalised to its full
  // thrust, which the air density at the hold altitude scales)
  const auto& mr = dynamic_cast<const sim::Multirotor&>(h.vehicle().model());
  const double sigma =
      h.vehicle().environment().atmosphere(h.truth_p()).density_kg_m3 / mr.params().reference_density_kg_m3;
  const double true_hover = mr.params().body.mass_kg * kStandardGravity /
                            (4.0 * sigma * mr.params().motor.thrust_coefficient_n_s2 *
                             mr.params().motor.omega_max_rad_s * mr.params().motor.omega_max_rad_s);
  const double max_error = hold_error(h, 20.0);
  const double learnt = h.fc().status().hover_thrust;
  std::printf(
      "[mismatch %s] simulated mass %.3f kg, Ixx %.4f kg m^2; hover thrust: airframe %.3f, true %.3f, learnt %.3f; 20 "
      "s hold max error %.3f m\n",
      GetParam().name, mr.params().body.mass_kg, mr.params().body.inertia_body_kg_m2(0, 0),
      h.fc().parameters().get("MPC_THR_HOVER"), true_hover, learnt, max_error);
  EXPECT_NEAR(learnt, true_hover, 0.03);
  EXPECT_LT(max_error, 0.3);
  ASSERT_TRUE(h.fc().land().accepted());
  ASSERT_TRUE(h.run_until([&] { return landed_and_disarmed(h); }, 40.0));
  // then a whole mission on the same vehicle
  fly_square_mission(h, true);
}

INSTANTIATE_TEST_SUITE_P(Seeds, GcsMissionInTurbulence,
                         ::testing::Combine(::testing::Values(1, 2, 3), ::testing::Values(0.0, 14.0, 60.0)));

TEST(FlightTest, OffboardPositionThenVelocityThenTimeoutHolds) {
  FlightHarness h(windy(5));
  takeoff_to(h, 5.0);
  h.run_for(2.0);
  // the local frame is the autopilot's; judge displacements, which do not depend on its origin
  const Vec3 est0 = h.status().estimate.p_ned_m;
  const Vec3 truth0 = h.truth_p();
  const Vec3 gps0 = h.gps_error();
  PositionTarget target;
  target.frame = mav_frame::kLocalNed;
  target.type_mask = 8 | 16 | 32 | 64 | 128 | 256 | 2048;  // position + yaw
  target.p_ned_m = est0 + Vec3(10.0, -5.0, -3.0);
  target.yaw_rad = 0.5;
  double next_send = 0.0;
  bool streaming = true;
  h.set_hook([&](FlightHarness& hh) {
    if (streaming && hh.t_s() >= next_send) {
      next_send = hh.t_s() + 0.05;
      target.t_us = hh.t_us();
      hh.fc().on_position_target(target);
    }
  });
  // offboard needs setpoints first
  h.run_for(0.2);
  ASSERT_TRUE(h.fc().set_mode(FlightMode::kOffboard).accepted());
  h.run_for(15.0);
  EXPECT_EQ(h.status().mode, FlightMode::kOffboard);
  const Vec3 moved = h.truth_p() - truth0;
  std::printf("[offboard] position setpoint (10, -5, -3) m: moved (%.2f, %.2f, %.2f) m\n", moved.x(), moved.y(),
              moved.z());
  EXPECT_LT((moved - Vec3(10.0, -5.0, -3.0)).norm(), 0.5 + horizontal(h.gps_error() - gps0));
  EXPECT_NEAR(euler_from_quat(h.vehicle().truth().state.q_ned_body).yaw_rad, 0.5, 0.05);

  // velocity setpoints in the body-aligned frame: 2 m/s forward at heading 0.5 rad
  target.frame = mav_frame::kBodyNed;
  target.type_mask = 1 | 2 | 4 | 64 | 128 | 256 | 1024 | 2048;  // velocity only
  target.v_ned_m_s = Vec3(2.0, 0.0, 0.0);
  h.run_for(6.0);
  const Vec3 v = h.truth_v();
  std::printf("[offboard] velocity setpoint 2 m/s forward: (%.2f, %.2f, %.2f) m/s\n", v.x(), v.y(), v.z());
  EXPECT_NEAR(v.x(), 2.0 * std::cos(0.5), 0.3);
  EXPECT_NEAR(v.y(), 2.0 * std::sin(0.5), 0.3);
  EXPECT_NEAR(v.z(), 0.0, 0.2);

  // setpoints stop: hold after COM_OF_LOSS_T (0.5 s)
  streaming = false;
  const double stop_t = h.t_s();
  ASSERT_TRUE(h.run_until([&] { return h.status().mode == FlightMode::kHold; }, 2.0));
  EXPECT_NEAR(h.t_s() - stop_t, 0.5, 0.1);
  bool warned = false;
  for (const auto& e : h.events()) warned |= e.event.text.find("Offboard setpoints lost") != std::string::npos;
  EXPECT_TRUE(warned);
  h.run_for(5.0);
  EXPECT_LT(h.truth_v().norm(), 0.3);
  const Vec3 p_hold = h.truth_p();
  h.run_for(5.0);
  EXPECT_LT((h.truth_p() - p_hold).norm(), 0.5);
}

TEST(FlightTest, ReturnToLaunchFromThirtyMetres) {
  FlightHarness h(windy(3));
  h.fc().parameters().set("RTL_RETURN_ALT", 15.0);
  const Vec3 home_truth = h.truth_p();
  takeoff_to(h, 10.0);
  const geo::GeodeticPosition away = h.vehicle().environment().geodesy().geodetic_from_ned(Vec3(0.0, 30.0, 0.0));
  ASSERT_TRUE(h.fc().reposition(away.lat_deg, away.lon_deg, NAN).accepted());
  ASSERT_TRUE(h.run_until(
      [&] { return horizontal(h.truth_p() - home_truth - Vec3(0, 30, 0)) < 1.5 && h.truth_v().norm() < 0.3; }, 30.0));
  ASSERT_TRUE(h.fc().return_to_launch().accepted());
  double max_height = 0.0;
  h.set_hook([&](FlightHarness& hh) { max_height = std::max(max_height, -hh.truth_p().z()); });
  ASSERT_TRUE(h.run_until([&] { return landed_and_disarmed(h); }, 90.0)) << "did not land";
  const double error = horizontal(h.truth_p() - home_truth);
  std::printf("[rtl] from 30 m: landed %.2f m from home, climbed to %.1f m\n", error, max_height);
  EXPECT_LT(error, 1.0);
  EXPECT_NEAR(max_height, 15.2, 0.8);  // RTL_RETURN_ALT above home (+ the 0.2 m of the body on the ground)
}

TEST(FlightTest, ArmingRefusedWithoutGpsFix) {
  FlightHarnessOptions o = windy();
  o.gps_fix_type = 1;  // no fix
  FlightHarness h(o);
  h.run_for(5.0);
  const CommandOutcome outcome = h.fc().arm();
  EXPECT_EQ(outcome.result, CommandResult::kTemporarilyRejected);
  EXPECT_EQ(outcome.reason, "Arming denied: GPS fix too low");
  EXPECT_FALSE(h.status().armed);
  EXPECT_FALSE(h.status().estimate.position_valid);

  FlightHarnessOptions none = windy();
  none.gps = false;
  FlightHarness h2(none);
  h2.run_for(3.0);
  EXPECT_EQ(h2.fc().arm().reason, "Arming denied: no GPS data");
  // allowed without GPS only where the mode needs no position
  ASSERT_TRUE(h2.fc().parameters().set("COM_ARM_WO_GPS", 1));
  EXPECT_FALSE(h2.fc().arm().accepted());  // Hold needs a position
}

TEST(FlightTest, ArmingWaitsForTheEstimateThenSucceeds) {
  FlightHarness h(windy());
  h.run_for(0.1);
  const CommandOutcome early = h.fc().arm();
  EXPECT_FALSE(early.accepted());
  EXPECT_EQ(early.reason.rfind("Arming denied: ", 0), 0u) << early.reason;
  EXPECT_FALSE(h.status().armed);
  ASSERT_TRUE(h.arm_when_ready(10.0));
  h.step();
  std::printf("[arming] armed %.1f s after start\n", h.t_s());
  EXPECT_LT(h.t_s(), 5.0);
  EXPECT_TRUE(h.status().armed);
  EXPECT_TRUE(h.status().home_set);
  EXPECT_GE(h.count_events(Event::kArmed), 1);
  // not taking off: auto-disarm after COM_DISARM_PRFLT (10 s)
  ASSERT_TRUE(h.run_until([&] { return !h.status().armed; }, 12.0));
  EXPECT_GE(h.count_events(Event::kDisarmed), 1);
}

TEST(FlightTest, PrecisionLandingOnATargetThreeMetresAway) {
  FlightHarnessOptions o = windy(9);
  o.rangefinder = true;
  FlightHarness h(o);
  const Vec3 target = h.truth_p() + Vec3(2.0, -2.2, 0.0);
  const Vec3 target_ground(target.x(), target.y(), 0.0);
  ASSERT_NEAR(horizontal(target - h.truth_p()), 3.0, 0.05);
  Rng noise(99);
  double next_send = 0.0;
  h.set_hook([&](FlightHarness& hh) {
    if (hh.t_s() < next_send) return;
    next_send = hh.t_s() + 0.05;  // a 20 Hz camera
    const sim::RigidBodyState& s = hh.vehicle().truth().state;
    LandingTargetInput lt;
    lt.t_us = hh.t_us();
    lt.position_valid = true;
    lt.frame = mav_frame::kBodyFrd;
    lt.p_m = s.q_ned_body.conjugate() * (target_ground - s.p_ned_m) +
             Vec3(noise.gaussian(0.02), noise.gaussian(0.02), noise.gaussian(0.02));
    hh.fc().on_landing_target(lt);
  });
  takeoff_to(h, 8.0);
  ASSERT_TRUE(h.fc().set_mode(FlightMode::kPrecisionLand).accepted());
  ASSERT_TRUE(h.run_until([&] { return landed_and_disarmed(h); }, 60.0)) << "did not land";
  const double error = horizontal(h.truth_p() - target_ground);
  std::printf("[precland] landed %.3f m from the target\n", error);
  EXPECT_LT(error, 0.1);
  bool descended = false;
  for (const auto& e : h.events()) descended |= e.event.text == "Precision landing: descend above target";
  EXPECT_TRUE(descended);
}

TEST(FlightTest, PrecisionLandingFallsBackWithoutTarget) {
  FlightHarness h(windy(4));
  ASSERT_TRUE(h.fc().parameters().set("PLD_SRCH_TOUT", 2.0));
  takeoff_to(h, 5.0);
  const Vec3 p = h.truth_p();
  ASSERT_TRUE(h.fc().set_mode(FlightMode::kPrecisionLand).accepted());
  ASSERT_TRUE(h.run_until([&] { return landed_and_disarmed(h); }, 40.0));
  EXPECT_LT(horizontal(h.truth_p() - p), 1.0);
  bool fell_back = false;
  for (const auto& e : h.events()) fell_back |= e.event.text.find("landing normally") != std::string::npos;
  EXPECT_TRUE(fell_back);
}

TEST(FlightTest, HexaHoversAndLands) {
  FlightHarnessOptions o = windy(2);
  o.model = "hexa";
  o.gps_wander = false;
  FlightHarness h(o);
  EXPECT_EQ(h.fc().motor_count(), 6);
  takeoff_to(h, 6.0);
  h.run_for(8.0);
  const Vec3 hold = h.truth_p();
  const double max_error = hold_error(h, 10.0);
  std::printf("[hover hexa] 10 s in wind: max 3D error %.3f m\n", max_error);
  EXPECT_LT(max_error, 0.3);
  EXPECT_NEAR(-hold.z() - 0.2, 6.0, 0.4);
  ASSERT_TRUE(h.fc().land().accepted());
  ASSERT_TRUE(h.run_until([&] { return landed_and_disarmed(h); }, 30.0));
}

}  // namespace
}  // namespace hilsim::autopilot
