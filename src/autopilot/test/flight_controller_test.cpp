#include "autopilot/flight_controller.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <set>

#include "autopilot/mission_executor.h"
#include "autopilot/test/flight_harness.h"
#include "math/rotation.h"

// counts heap allocations while g_count_allocations is set (this test binary only)
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace hilsim::autopilot {
namespace {

using testing::FlightHarness;
using testing::FlightHarnessOptions;

TEST(FlightControllerTest, ParametersHavePx4NamesAndRanges) {
  FlightController fc({});
  const ParameterSet& params = fc.parameters();
  EXPECT_GT(params.size(), 90u);
  std::set<std::string> names;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Parameter& p = params.at(i);
    EXPECT_LE(p.name.size(), 16u) << p.name;
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_GE(p.value, p.min) << p.name;
    EXPECT_LE(p.value, p.max) << p.name;
    EXPECT_FALSE(p.description.empty()) << p.name;
  }
  for (const char* name : {"MC_ROLL_P", "MC_ROLLRATE_P", "MPC_XY_VEL_MAX", "MPC_Z_VEL_MAX_UP", "MPC_Z_VEL_MAX_DN",
                           "MPC_TILTMAX_AIR", "MPC_LAND_SPEED", "MIS_TAKEOFF_ALT", "NAV_ACC_RAD", "RTL_RETURN_ALT",
                           "COM_DISARM_LAND", "COM_OF_LOSS_T", "PLD_HACC_RAD", "EKF2_GPS_DELAY"}) {
    EXPECT_NE(params.find(name), nullptr) << name;
  }
  // the hover thrust default comes from the airframe: x500 about 0.59
  EXPECT_NEAR(params.get("MPC_THR_HOVER"), 0.59, 0.011);
  std::string error;
  EXPECT_FALSE(fc.parameters().set("MPC_TILTMAX_AIR", 120.0, &error));
  EXPECT_NE(error.find("MPC_TILTMAX_AIR"), std::string::npos);
  EXPECT_EQ(std::string(to_string(FlightMode::kPrecisionLand)), "Precision land");
}

TEST(FlightControllerTest, RefusesCommandsItCannotFollow) {
  FlightHarness h;
  h.run_for(3.0);
  FlightController& fc = h.fc();
  EXPECT_EQ(fc.takeoff(5.0).reason, "Takeoff denied: not armed");
  EXPECT_EQ(fc.set_mode(FlightMode::kOffboard).reason, "Offboard denied: no setpoints");
  EXPECT_EQ(fc.set_mode(FlightMode::kPosition).reason, "Mode denied: no manual control input");
  EXPECT_EQ(fc.start_mission().reason, "Mission rejected: no mission");
  EXPECT_EQ(fc.set_current_mission_item(4).result, CommandResult::kDenied);
  EXPECT_EQ(fc.disarm().result, CommandResult::kAccepted);  // already disarmed
  ASSERT_TRUE(h.arm_when_ready(5.0));
  ASSERT_TRUE(fc.takeoff(5.0).accepted());
  h.run_for(4.0);
  const CommandOutcome in_air = fc.disarm();
  EXPECT_EQ(in_air.result, CommandResult::kDenied);
  EXPECT_EQ(in_air.reason, "Disarming denied: not landed");
  EXPECT_TRUE(h.status().armed);
  EXPECT_TRUE(fc.disarm(true).accepted());
  EXPECT_FALSE(h.status().armed);
}

TEST(FlightControllerTest, ReportsSensorsPresentAndHealthy) {
  FlightHarnessOptions o;
  o.rangefinder = true;
  FlightHarness h(o);
  h.run_for(3.0);
  const Status& s = h.status();
  const std::uint32_t sensors = 1 | 2 | 4 | 8 | 32 | 256;  // gyro, accel, mag, baro, GPS, laser
  EXPECT_EQ(s.sensors_present_bits & sensors, sensors);
  EXPECT_EQ(s.sensors_health_bits & sensors, sensors);
  EXPECT_NE(s.sensors_health_bits & (1u << 21), 0u);  // AHRS
  EXPECT_NE(s.sensors_health_bits & (1u << 28), 0u);  // pre-arm checks pass
  EXPECT_TRUE(s.sensors_ok);
  EXPECT_TRUE(s.estimate.position_valid);
  EXPECT_TRUE(s.home_set);
  // the estimate in geodetic terms is where the simulation says, within the GPS error
  const geo::GeodeticPosition truth = h.vehicle().environment().geodesy().geodetic_from_ned(h.truth_p());
  const Vec3 d = h.vehicle().environment().geodesy().ned_from_geodetic(
      {s.estimate.lat_deg, s.estimate.lon_deg, s.estimate.alt_msl_m});
  EXPECT_LT(std::hypot(d.x() - h.truth_p().x(), d.y() - h.truth_p().y()), 2.0);
  (void)truth;

  FlightHarnessOptions no_gps;
  no_gps.gps = false;
  FlightHarness h2(no_gps);
  h2.run_for(3.0);
  EXPECT_EQ(h2.status().sensors_present_bits & 32u, 0u);
  EXPECT_EQ(h2.status().sensors_health_bits & (1u << 28), 0u);
}

TEST(FlightControllerTest, ParameterChangesApplyInFlight) {
  FlightHarness h;
  ASSERT_TRUE(h.fc().parameters().set("MPC_TKO_SPEED", 1.0));
  ASSERT_TRUE(h.arm_when_ready(5.0));
  ASSERT_TRUE(h.fc().takeoff(12.0).accepted());
  h.run_for(5.0);
  EXPECT_NEAR(-h.truth_v().z(), 1.0, 0.1);
  ASSERT_TRUE(h.fc().parameters().set("MPC_TKO_SPEED", 2.5));
  h.run_for(2.0);
  EXPECT_NEAR(-h.truth_v().z(), 2.5, 0.15);
}

// steps the vehicle and feeds the controller by hand, counting allocations in the controller's calls only
long allocations_over(FlightHarness& h, int cycles) {
  sim::Vehicle& v = h.vehicle();
  FlightController& fc = h.fc();
  std::array<double, 16> u = fc.update(h.t_us());
  long allocations = 0;
  for (int i = 0; i < cycles; ++i) {
    sim::ActuatorInput in;
    in.armed = fc.status().armed;
    for (int k = 0; k < 16; ++k) in.controls[k] = u[k];
    v.step(in);
    const sim::SensorOutputs& s = v.sensors();
    const std::uint64_t t = ns_to_us(s.t_ns);
    g_allocations = 0;
    g_count_allocations = true;
    if (s.mag_updated()) fc.on_mag({t, s.mag.field_frd_gauss});
    if (s.baro_updated()) fc.on_baro({t, s.baro.pressure_hpa, s.baro.temperature_c, s.baro.pressure_altitude_m});
    if (s.gps_updated) fc.on_gps(testing::gps_input(s.gps, t));
    fc.on_imu({t, s.imu.accel_frd_m_s2, s.imu.gyro_frd_rad_s});
    u = fc.update(t);
    const std::vector<Event> none = fc.take_events();
    g_count_allocations = false;
    allocations += g_allocations;
    EXPECT_TRUE(none.empty());
  }
  return allocations;
}

TEST(FlightControllerTest, NoAllocationInTheSensorAndControlPath) {
  // the counter sees an allocation
  g_allocations = 0;
  g_count_allocations = true;
  std::vector<double>* probe = new std::vector<double>(3);
  g_count_allocations = false;
  delete probe;
  ASSERT_GE(g_allocations.load(), 2);

  // 10 s of hover in wind
  FlightHarnessOptions o;
  o.wind_mean_ned_m_s = Vec3(2.0, 2.0, 0.0);
  o.turbulence = true;
  FlightHarness h(o);
  ASSERT_TRUE(h.arm_when_ready(5.0));
  ASSERT_TRUE(h.fc().takeoff(5.0).accepted());
  ASSERT_TRUE(h.run_until([&] { return h.status().mode == FlightMode::kHold; }, 20.0));
  h.run_for(2.0);
  (void)h.fc().take_events();
  EXPECT_EQ(allocations_over(h, 2500), 0);
  EXPECT_TRUE(h.status().armed);

  // on the ground, disarmed, with the arming checks failing every cycle (no GPS fix)
  FlightHarnessOptions no_fix;
  no_fix.gps_fix_type = 1;
  FlightHarness g(no_fix);
  g.run_for(3.0);
  (void)g.fc().take_events();
  EXPECT_EQ(allocations_over(g, 500), 0);
  EXPECT_FALSE(g.status().armed);
}

TEST(FlightControllerTest, ManualPositionModeFliesTheSticks) {
  FlightHarness h;
  ASSERT_TRUE(h.fc().parameters().set("MPC_VEL_MANUAL", 3.0));
  ManualInput sticks;
  bool sending = true;
  double next = 0.0;
  h.set_hook([&](FlightHarness& hh) {
    if (sending && hh.t_s() >= next) {
      next = hh.t_s() + 0.05;
      sticks.t_us = hh.t_us();
      hh.fc().on_manual(sticks);
    }
  });
  ASSERT_TRUE(h.arm_when_ready(5.0));
  ASSERT_TRUE(h.fc().set_mode(FlightMode::kPosition).accepted());
  // throttle up: take off and climb
  sticks.z = 1.0;
  h.run_for(4.0);
  EXPECT_FALSE(h.status().landed == LandedState::kOnGround);
  EXPECT_LT(h.truth_v().z(), -2.0);
  // centred: altitude held
  sticks.z = 0.5;
  h.run_for(3.0);
  const double z = h.truth_p().z();
  h.run_for(3.0);
  EXPECT_NEAR(h.truth_p().z(), z, 0.3);
  // full forward at heading north: 3 m/s north
  sticks.x = 1.0;
  h.run_for(4.0);
  EXPECT_NEAR(h.truth_v().x(), 3.0, 0.3);
  EXPECT_NEAR(h.truth_v().y(), 0.0, 0.3);
  // released: brakes and holds
  sticks.x = 0.0;
  h.run_for(4.0);
  const Vec3 p = h.truth_p();
  h.run_for(3.0);
  EXPECT_LT((h.truth_p() - p).norm(), 0.3);
  // sticks lost: hold after COM_RC_LOSS_T
  sending = false;
  ASSERT_TRUE(h.run_until([&] { return h.status().mode == FlightMode::kHold; }, 1.0));
  EXPECT_TRUE(h.status().armed);
}

TEST(FlightControllerTest, LandingTargetFromAnglesMatchesThePosition) {
  FlightHarness h;
  ASSERT_TRUE(h.arm_when_ready(5.0));
  ASSERT_TRUE(h.fc().takeoff(5.0).accepted());
  ASSERT_TRUE(h.run_until([&] { return h.status().mode == FlightMode::kHold; }, 20.0));
  const Vec3 body(1.0, 0.5, 5.0);
  LandingTargetInput by_angles;
  by_angles.t_us = h.t_us();
  by_angles.position_valid = false;
  by_angles.angle_x_rad = std::atan(1.0 / 5.0);
  by_angles.angle_y_rad = std::atan(0.5 / 5.0);
  by_angles.distance_m = body.norm();
  h.fc().on_landing_target(by_angles);
  h.step();
  const Status& s = h.status();
  ASSERT_TRUE(s.landing_target_valid);
  const Vec3 expected = s.estimate.p_ned_m + s.estimate.q_ned_body * body;
  EXPECT_LT((s.landing_target_ned_m - expected).norm(), 0.05);
}

TEST(FlightControllerTest, EventsAreMovedOut) {
  FlightHarness h;
  h.run_for(2.0);
  ASSERT_TRUE(h.fc().arm(true).accepted());
  std::vector<Event> events = h.fc().take_events();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind, Event::kArmed);
  EXPECT_TRUE(h.fc().take_events().empty());
}

}  // namespace
}  // namespace hilsim::autopilot
