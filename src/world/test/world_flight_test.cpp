// The vehicle model and the world together, as a session steps them: a wall
// impact, a landing on a box, a terrain-following hover.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "math/rotation.h"
#include "sim/model_preset.h"
#include "sim/vehicle.h"
#include "world/contact_reaction.h"

namespace hilsim::world {
namespace {

std::string world_file(const std::string& name) { return std::string(HILSIM_SOURCE_DIR) + "/worlds/" + name; }

// hover command of the x500: m g = 4 k w^2, w = 150 + 850 u
double x500_hover_u() {
  const double w = std::sqrt(2.064 * kStandardGravity / (4 * 8.54858e-6));
  return (w - 150.0) / 850.0;
}

struct Flight {
  std::unique_ptr<World> world;
  std::unique_ptr<WorldCoupling> coupling;
  std::unique_ptr<sim::Vehicle> vehicle;
  sim::ActuatorInput u;

  Flight(const WorldConfig& config, const sim::RigidBodyState& start, bool rangefinder = false) {
    VehicleEntry e;
    e.name = "x500";
    e.shape = sim::load_collision_shape("x500");
    e.initial = start;
    world = std::make_unique<World>(config, std::vector<VehicleEntry>{e});
    auto view = world->make_view(0);
    sim::VehicleSetup setup;
    setup.initial = start;
    setup.start_on_ground = false;
    setup.sensors.rangefinder.enabled = rangefinder;
    setup.sensors.rangefinder.rate_hz = 50;
    coupling = std::make_unique<WorldCoupling>(std::move(view), e.shape, 1.0 / setup.sim_rate_hz);
    vehicle = std::make_unique<sim::Vehicle>(sim::load_model("x500"), setup, &coupling->view());
    coupling->before_step(0);
    coupling->after_step(0, vehicle->truth().state);
    u.armed = true;
  }
  void motors(double c) {
    for (int i = 0; i < 4; ++i) u.controls[static_cast<std::size_t>(i)] = c;
  }
  int step() {
    const sim::ExternalWrench& w = coupling->before_step(vehicle->time_ns() + vehicle->period_ns());
    vehicle->step(u, w);
    return coupling->after_step(vehicle->time_ns(), vehicle->truth().state);
  }
  const sim::RigidBodyState& x() const { return vehicle->truth().state; }
};

WorldConfig obstacles() {
  WorldConfig c;
  c.file = world_file("obstacles.xml");
  return c;
}

TEST(WorldFlight, WallImpactIsFeltWithinOneSimPeriodAndTheVehicleBounces) {
  sim::RigidBodyState start;
  start.p_ned_m = Vec3(23.5, 0, -3);
  start.v_ned_m_s = Vec3(5, 0, 0);  // at the north wall, whose face is at 24.8 m
  Flight f(obstacles(), start);
  f.motors(x500_hover_u());
  int first_contact_step = -1;
  double v_before = 0;
  for (int k = 0; k < 250 && first_contact_step < 0; ++k) {
    v_before = f.x().v_ned_m_s.x();
    if (f.step() > 0) first_contact_step = k;
  }
  ASSERT_GE(first_contact_step, 0) << "never reached the wall";
  EXPECT_LT(f.coupling->wrench().force_ned_n.x(), 0.0) << "the wall pushes back";
  EXPECT_EQ(f.coupling->reaction().impacts(), 1u);
  // the step after detection already decelerates hard (more than drag could)
  const double v_detect = f.x().v_ned_m_s.x();
  EXPECT_NEAR(v_detect, v_before, 0.05) << "contact found at the end of a step changes nothing in that step";
  f.step();
  EXPECT_LT(f.x().v_ned_m_s.x(), v_detect - 0.02);
  EXPECT_LT(f.vehicle->truth().a_ned_m_s2.x(), -5.0);
  // it bounces off: moving south within 0.3 s, and it never passed the wall
  double max_north = 0, max_rate = 0;
  for (int k = 0; k < 75; ++k) {
    f.step();
    max_north = std::max(max_north, f.x().p_ned_m.x());
    max_rate = std::max(max_rate, f.x().omega_body_rad_s.norm());
  }
  EXPECT_LT(f.x().v_ned_m_s.x(), 0.0);
  EXPECT_LT(max_north, 24.8);
  EXPECT_GT(max_rate, 0.3) << "an impact above the centre of mass pitches it";
}

TEST(WorldFlight, DroppedOnAPlatformItRestsOnTheTopAndTheRangefinderSeesIt) {
  sim::RigidBodyState start;
  start.p_ned_m = Vec3(-8, 15, -3);  // above the platform, top 1.5 m up
  Flight f(obstacles(), start, true);
  f.u.armed = false;
  for (int k = 0; k < 750; ++k) f.step();
  // feet 0.2 m below the centre stand on the top (a few mm into the spring)
  EXPECT_NEAR(f.x().p_ned_m.z(), -1.5 - 0.2, 0.01);
  EXPECT_LT(f.x().v_ned_m_s.norm(), 0.01);
  EXPECT_TRUE(f.vehicle->truth().on_ground);
  const sim::RangeSample& r = f.vehicle->sensors().range;
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.distance_m, 0.2, 0.05) << "the platform's top, not the floor 1.5 m further down";
}

TEST(WorldFlight, HoverAtConstantHeightAboveASlopeWithTheRangefinder) {
  WorldConfig c;
  c.file = world_file("flat.xml");
  c.terrain.heightmap = world_file("slope.png");
  c.terrain.size_x_m = 60;
  c.terrain.size_y_m = 60;
  c.terrain.height_m = 9;  // 1.5 m per 10 m northwards
  sim::RigidBodyState start;
  start.p_ned_m = Vec3(-20, 0, -1.5 - 3.0);
  start.v_ned_m_s = Vec3(3, 0, 0);
  Flight f(c, start, true);
  const double hover = x500_hover_u();
  double integral = 0, worst = 0, ground_start = 0, ground_end = 0;
  ground_start = f.coupling->view().ground_z_ned_m(f.x().p_ned_m.x(), f.x().p_ned_m.y());
  double last_agl = 3.0, agl_rate = 0.0;
  TimeNs last_t = 0;
  for (int k = 0; k < 250 * 10; ++k) {
    // a PID on the rangefinder's height and its rate, as a terrain follower would
    const sim::RangeSample& r = f.vehicle->sensors().range;
    if (r.valid && r.t_ns != last_t) {
      if (last_t > 0) agl_rate = (r.distance_m - last_agl) / ns_to_s(r.t_ns - last_t);
      last_agl = r.distance_m;
      last_t = r.t_ns;
    }
    const double err = 3.0 - last_agl;
    integral += err / 250.0;
    f.motors(std::clamp(hover + 0.15 * err - 0.15 * agl_rate + 0.05 * integral, 0.0, 1.0));
    f.step();
    const double truth_agl =
        f.coupling->view().ground_z_ned_m(f.x().p_ned_m.x(), f.x().p_ned_m.y()) - f.x().p_ned_m.z();
    if (k > 500) worst = std::max(worst, std::abs(truth_agl - 3.0));
  }
  ground_end = f.coupling->view().ground_z_ned_m(f.x().p_ned_m.x(), f.x().p_ned_m.y());
  EXPECT_GT(ground_start - ground_end, 1.5) << "it flew up the slope";
  EXPECT_LT(worst, 0.3) << "height above the terrain held";
}

}  // namespace
}  // namespace hilsim::world
