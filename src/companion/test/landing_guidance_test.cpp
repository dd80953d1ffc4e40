// The offboard guidance in a closed loop with a vehicle that follows its
// position setpoints (first order, 1.5 s time constant, speed-limited) and
// a camera that sees the pad within a cone below it, with noise.
#include "companion/landing_guidance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace hilsim::companion {
namespace {

struct Loop {
  GuidanceConfig config;
  LandingGuidance guidance;
  Vec3 p = Vec3(2.0, 6.0, -12.0), v = Vec3::Zero();
  Vec3 pad = Vec3(0, 0, 0);
  bool armed = true, camera_on = true;
  double t = 0;
  std::vector<std::string> events;
  int offboard_requests = 0, land_requests = 0, hold_requests = 0;
  double pause_check_z = NAN;
  std::mt19937 rng{3};
  int frame_every = 2;  // guidance ticks (20 Hz) per camera measurement

  explicit Loop(GuidanceMethod m = GuidanceMethod::kOffboard) : config(make(m)), guidance(config) {}
  static GuidanceConfig make(GuidanceMethod m) {
    GuidanceConfig c;
    c.method = m;
    return c;
  }
  // 20 Hz guidance, a camera frame every other tick (10 Hz)
  void run(double seconds) {
    std::normal_distribution<double> noise(0.0, 0.02);
    for (const double end = t + seconds; t < end; t += 0.05) {
      const double height = pad.z() - p.z();
      const bool in_view = camera_on && (p - pad).head<2>().norm() < 0.6 * height;
      if (in_view && std::lround(t * 20) % frame_every == 0)
        guidance.on_pad(t, pad + Vec3(noise(rng), noise(rng), noise(rng)));
      LandingGuidance::Vehicle veh;
      veh.t_s = t;
      veh.p_ned_m = p;
      veh.v_ned_m_s = v;
      veh.armed = armed;
      veh.in_air = p.z() < -0.05;
      veh.at_last_item = true;
      const LandingGuidance::Output out = guidance.update(veh);
      if (out.event) events.push_back(out.event);
      offboard_requests += out.request_offboard;
      land_requests += out.request_land;
      hold_requests += out.request_hold;
      if (out.setpoint) {
        Vec3 dv = (out.p_ned_m - p) / 1.5;
        if (dv.norm() > 3.0) dv *= 3.0 / dv.norm();
        v = dv;
      } else {
        v = Vec3::Zero();
      }
      if (guidance.phase() == LandingGuidance::Phase::kLand) v = Vec3(0, 0, 0.5);  // the autopilot's landing
      p += v * 0.05;
      if (p.z() >= 0) {
        p.z() = 0;
        armed = false;
      }
    }
  }
};

TEST(LandingGuidance, TakesOverAtTheApproachPointAndLandsOnThePad) {
  Loop loop;
  loop.run(60);
  ASSERT_GE(loop.events.size(), 4u);
  EXPECT_EQ(loop.events.front(), std::string("takeover: pad in view, aligning"));
  EXPECT_EQ(loop.guidance.phase(), LandingGuidance::Phase::kDone);
  EXPECT_GT(loop.offboard_requests, 0);
  EXPECT_EQ(loop.land_requests, 1);
  EXPECT_EQ(loop.hold_requests, 0);
  EXPECT_LT((loop.p - loop.pad).head<2>().norm(), 0.1);
}

TEST(LandingGuidance, ASlowCompanionStillDescendsOnlySlower) {
  Loop fast, slow;
  slow.frame_every = 20;  // one measurement a second
  fast.run(120);
  slow.run(120);
  EXPECT_EQ(slow.guidance.phase(), LandingGuidance::Phase::kDone);
  EXPECT_LT((slow.p - slow.pad).head<2>().norm(), 0.1);
  EXPECT_EQ(fast.guidance.phase(), LandingGuidance::Phase::kDone);
}

TEST(LandingGuidance, SearchesWhenThePadIsOutOfViewAndFindsIt) {
  Loop loop;
  loop.p = Vec3(9.0, -7.0, -8.0);  // pad outside the 0.6 h cone
  loop.run(120);
  ASSERT_FALSE(loop.events.empty());
  EXPECT_EQ(loop.events.front(), std::string("takeover: searching for the pad"));
  EXPECT_EQ(loop.events[1], std::string("pad found: aligning"));
  EXPECT_EQ(loop.guidance.phase(), LandingGuidance::Phase::kDone);
  EXPECT_LT((loop.p - loop.pad).head<2>().norm(), 0.1);
}

TEST(LandingGuidance, PausesTheDescentWhenThePadIsLostAndHoldsWhenItStaysLost) {
  Loop loop;
  loop.run(12);  // aligned and descending
  ASSERT_EQ(loop.guidance.phase(), LandingGuidance::Phase::kDescend);
  loop.camera_on = false;
  loop.run(2.0);
  const double z_paused = loop.p.z();
  loop.run(3.0);
  EXPECT_NEAR(loop.p.z(), z_paused, 0.05);  // not descending blind
  EXPECT_EQ(loop.hold_requests, 0);
  loop.run(5.0);  // lost for 10 s > lost_abort_s
  EXPECT_EQ(loop.guidance.phase(), LandingGuidance::Phase::kHold);
  EXPECT_EQ(loop.hold_requests, 1);
}

TEST(LandingGuidance, RejectsAnOutlierButFollowsAPadThatMoved) {
  LandingGuidance g;
  for (int i = 0; i < 8; ++i) g.on_pad(0.1 * i, Vec3(1, 1, 0));
  g.on_pad(0.9, Vec3(5, 5, 0));
  EXPECT_NEAR((g.pad_ned_m() - Vec3(1, 1, 0)).norm(), 0, 1e-9);
  for (int i = 0; i < 4; ++i) g.on_pad(1.0 + 0.1 * i, Vec3(5, 5, 0));
  EXPECT_NEAR((g.pad_ned_m() - Vec3(5, 5, 0)).norm(), 0, 1e-9);
}

TEST(LandingGuidance, LandingTargetMethodNeverFliesTheVehicle) {
  Loop loop(GuidanceMethod::kLandingTarget);
  loop.run(20);
  EXPECT_EQ(loop.guidance.phase(), LandingGuidance::Phase::kWait);
  EXPECT_EQ(loop.offboard_requests, 0);
  EXPECT_TRUE(loop.guidance.pad_known());
  EXPECT_NEAR(loop.p.z(), -12.0, 1e-9);
}

}  // namespace
}  // namespace hilsim::companion
