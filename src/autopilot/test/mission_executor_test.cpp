#include "autopilot/mission_executor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hilsim::autopilot {
namespace {

constexpr double kHomeAlt = 488.0;

class MissionExecutorTest : public ::testing::Test {
 protected:
  MissionExecutorTest() : geodesy_({47.397742, 8.545594, kHomeAlt}) {
    frame_.geodesy = &geodesy_;
    frame_.home_alt_msl_m = kHomeAlt;
  }
  MissionItem global(std::uint16_t cmd, const Vec3& p_ned, double rel_alt) const {
    const geo::GeodeticPosition g = geodesy_.geodetic_from_ned(p_ned);
    MissionItem item;
    item.command = cmd;
    item.frame = mav_frame::kGlobalRelativeAltInt;
    item.lat_deg = g.lat_deg;
    item.lon_deg = g.lon_deg;
    item.alt_m = rel_alt;
    return item;
  }
  NavCommand step(const Vec3& p, bool landed, double t, MissionStepEvents* ev = nullptr) {
    MissionContext ctx;
    ctx.t_s = t;
    ctx.p_ned_m = p;
    ctx.landed = landed;
    ctx.frame = frame_;
    MissionStepEvents local;
    return exec_.update(ctx, ev ? ev : &local);
  }
  geo::Geodesy geodesy_;
  MissionFrame frame_;
  MissionExecutor exec_;
};

TEST_F(MissionExecutorTest, ResolvesFrames) {
  frame_.current_ned_m = Vec3(1, 2, -3);
  const MissionItem rel = global(mav_cmd::kNavWaypoint, Vec3(10, -5, 0), 12.0);
  const Vec3 p = *mission_item_position_ned(rel, frame_);
  EXPECT_NEAR(p.x(), 10.0, 1e-3);
  EXPECT_NEAR(p.y(), -5.0, 1e-3);
  EXPECT_NEAR(p.z(), -12.0, 1e-3);
  MissionItem msl = rel;
  msl.frame = mav_frame::kGlobalInt;
  msl.alt_m = kHomeAlt + 20.0;
  EXPECT_NEAR(mission_item_position_ned(msl, frame_)->z(), -20.0, 1e-3);
  MissionItem local;
  local.frame = mav_frame::kLocalNed;
  local.lat_deg = 4.0;
  local.lon_deg = 5.0;
  local.alt_m = -6.0;
  EXPECT_TRUE(mission_item_position_ned(local, frame_)->isApprox(Vec3(4, 5, -6)));
  // "here" for takeoff: current horizontal position
  MissionItem takeoff = rel;
  takeoff.command = mav_cmd::kNavTakeoff;
  takeoff.lat_deg = takeoff.lon_deg = 0.0;
  const Vec3 t = *mission_item_position_ned(takeoff, frame_);
  EXPECT_NEAR(t.x(), 1.0, 1e-9);
  EXPECT_NEAR(t.z(), -12.0, 1e-3);
  MissionItem body = rel;
  body.frame = mav_frame::kBodyFrd;
  EXPECT_FALSE(mission_item_position_ned(body, frame_).has_value());
  MissionFrame no_origin;
  EXPECT_FALSE(mission_item_position_ned(rel, no_origin).has_value());
}

TEST_F(MissionExecutorTest, StartRejectsEmptyAndUnsupportedFrames) {
  std::string error;
  EXPECT_FALSE(exec_.start(0, frame_, &error));
  EXPECT_EQ(error, "Mission rejected: no mission");
  MissionItem bad = global(mav_cmd::kNavWaypoint, Vec3(1, 1, 0), 5.0);
  bad.frame = mav_frame::kBodyNed;
  exec_.set_items({bad});
  EXPECT_FALSE(exec_.start(0, frame_, &error));
  EXPECT_NE(error.find("unsupported frame 8"), std::string::npos);
  exec_.set_items({global(mav_cmd::kNavWaypoint, Vec3(1, 1, 0), 5.0)});
  EXPECT_FALSE(exec_.start(3, frame_, &error));
  EXPECT_TRUE(exec_.start(0, frame_, &error));
}

TEST_F(MissionExecutorTest, ClimbsFirstThenFliesReachesAndHolds) {
  MissionItem wp1 = global(mav_cmd::kNavWaypoint, Vec3(20, 0, 0), 10.0);
  wp1.param1 = 2.0;  // hold 2 s
  MissionItem speed;
  speed.command = mav_cmd::kDoChangeSpeed;
  speed.frame = mav_frame::kMission;
  speed.param2 = 3.0;
  MissionItem wp2 = global(mav_cmd::kNavWaypoint, Vec3(20, 20, 0), 10.0);
  wp2.param2 = 0.5;  // acceptance radius
  exec_.set_items({wp1, speed, wp2});
  ASSERT_TRUE(exec_.start(0, frame_, nullptr));

  // on the ground: climb to the first item's altitude first
  NavCommand cmd = step(Vec3::Zero(), true, 0.0);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kTakeoff);
  EXPECT_NEAR(cmd.p_ned_m.z(), -10.0, 1e-3);
  EXPECT_NEAR(cmd.p_ned_m.x(), 0.0, 1e-9);
  cmd = step(Vec3(0, 0, -9.5), false, 5.0);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kGoto);
  EXPECT_NEAR(cmd.p_ned_m.x(), 20.0, 1e-3);
  EXPECT_TRUE(std::isnan(cmd.yaw_rad));

  // within NAV_ACC_RAD (2 m) and NAV_MC_ALT_RAD: reached, then held 2 s
  MissionStepEvents ev;
  cmd = step(Vec3(18.8, 0.5, -10.2), false, 10.0, &ev);
  EXPECT_EQ(ev.reached, 0);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kLoiter);
  cmd = step(Vec3(20, 0, -10), false, 11.0);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kLoiter);
  // after the hold: DO_CHANGE_SPEED passes at once, on to item 2 at 3 m/s
  ev = {};
  cmd = step(Vec3(20, 0, -10), false, 12.1, &ev);
  EXPECT_EQ(ev.current, 2);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kGoto);
  EXPECT_EQ(cmd.seq, 2);
  EXPECT_DOUBLE_EQ(cmd.speed_m_s, 3.0);
  // its own acceptance radius of 0.5 m
  ev = {};
  step(Vec3(20, 19.0, -10), false, 20.0, &ev);
  EXPECT_EQ(ev.reached, -1);
  step(Vec3(20, 19.6, -10), false, 21.0, &ev);
  EXPECT_EQ(ev.reached, 2);
  EXPECT_TRUE(ev.finished);  // no hold time: the last item ends the mission at once
  EXPECT_TRUE(exec_.finished());
  cmd = step(Vec3(20, 20, -10), false, 21.1, &ev);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kLoiter);
}

TEST_F(MissionExecutorTest, TakeoffLandAndReturnItems) {
  MissionItem takeoff = global(mav_cmd::kNavTakeoff, Vec3::Zero(), 5.0);
  takeoff.lat_deg = takeoff.lon_deg = 0.0;
  MissionItem loiter = global(mav_cmd::kNavLoiterTime, Vec3(5, 0, 0), 5.0);
  loiter.param1 = 3.0;
  MissionItem unknown;
  unknown.command = 31000;  // not supported: skipped
  MissionItem land = global(mav_cmd::kNavLand, Vec3(5, 5, 0), 0.0);
  land.param2 = 1;  // opportunistic precision landing
  exec_.set_items({takeoff, loiter, unknown, land});
  ASSERT_TRUE(exec_.start(0, frame_, nullptr));
  NavCommand cmd = step(Vec3::Zero(), true, 0.0);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kTakeoff);
  EXPECT_NEAR(cmd.p_ned_m.z(), -5.0, 1e-3);
  MissionStepEvents ev;
  cmd = step(Vec3(0, 0, -4.5), false, 4.0, &ev);
  EXPECT_EQ(ev.reached, 0);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kGoto);
  step(Vec3(5, 0, -5), false, 6.0);
  cmd = step(Vec3(5, 0, -5), false, 7.0);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kLoiter);
  ev = {};
  cmd = step(Vec3(5, 0, -5), false, 9.1, &ev);
  EXPECT_EQ(ev.skipped, 2);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kLand);
  EXPECT_EQ(cmd.precision_land, 1);
  EXPECT_NEAR(cmd.p_ned_m.y(), 5.0, 1e-3);
  // landed after being airborne: the land item is reached and the mission ends
  ev = {};
  cmd = step(Vec3(5, 5, 0), true, 20.0, &ev);
  EXPECT_EQ(ev.reached, 3);
  EXPECT_TRUE(ev.finished);
  EXPECT_EQ(cmd.kind, NavCommand::Kind::kNone);

  MissionItem rtl;
  rtl.command = mav_cmd::kNavReturnToLaunch;
  exec_.set_items({rtl});
  ASSERT_TRUE(exec_.start(0, frame_, nullptr));
  EXPECT_EQ(step(Vec3(10, 0, -10), false, 0.0).kind, NavCommand::Kind::kReturn);
  ASSERT_TRUE(exec_.set_current(0));
  EXPECT_FALSE(exec_.set_current(1));
}

}  // namespace
}  // namespace hilsim::autopilot
