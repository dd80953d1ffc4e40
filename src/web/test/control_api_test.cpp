#include "web/control_api.h"

#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "io/clock.h"
#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "web/test/web_fixture.h"
#include "web/view_model.h"

namespace hilsim::web {
namespace {

using json = nlohmann::json;
using testing::RunningCore;

json body_of(const ApiResponse& r) { return json::parse(r.body); }

TEST(ControlApi, BadInputIsRefusedWithAMessageNamingWhatIsWrong) {
  RunningCore rc;
  ControlApi api(*rc.core, false);
  auto expect = [&](const std::string& target, const std::string& body, int status, const std::string& words) {
    const ApiResponse r = api.post(target, body);
    EXPECT_EQ(r.status, status) << target << " " << body << " -> " << r.body;
    ASSERT_TRUE(body_of(r).contains("error")) << r.body;
    EXPECT_NE(body_of(r)["error"].get<std::string>().find(words), std::string::npos) << r.body;
  };
  expect("/api/sim", "not json", 400, "not JSON");
  expect("/api/sim", "[1, 2]", 400, "JSON object");
  // a number no double holds (found by control_api_fuzz: it escaped as out_of_range)
  expect("/api/sim", R"({"action": "speed", "value": 8e888})", 400, "not JSON");
  expect("/api/sim", "{}", 400, "'action' missing");
  expect("/api/sim", R"({"action": "fly"})", 400, "unknown action 'fly'");
  expect("/api/sim", R"({"action": "speed"})", 400, "'value' missing");
  expect("/api/sim", R"({"action": "speed", "value": -2})", 400, "'value' must be a number");
  expect("/api/sim", R"({"action": "step", "seconds": "soon"})", 400, "'seconds'");
  expect("/api/fault", R"({"fault": "gps_loss"})", 400, "'vehicle' missing");
  expect("/api/fault", R"({"vehicle": "bravo", "fault": "gps_loss"})", 404, "no vehicle named 'bravo'");
  expect("/api/fault", R"({"vehicle": 3, "fault": "gps_loss"})", 404, "no vehicle 3");
  expect("/api/fault", R"({"vehicle": 0, "fault": "meteor"})", 400, "unknown fault 'meteor'");
  expect("/api/fault", R"({"vehicle": 0, "fault": "motor_failure", "motor": 9})", 409, "motors 1..4");
  expect("/api/fault", R"({"vehicle": 0, "fault": "motor_failure"})", 400, "'motor' missing");
  expect("/api/fault", R"({"vehicle": 0, "fault": "gps_loss", "on": "yes"})", 400, "'on' must be");
  expect("/api/fault", R"({"vehicle": 0, "fault": "gps_jump", "offset_m": [1, 2]})", 400, "offset_m");
  // bytes that are not UTF-8, quoted back in the error: replaced, never thrown on (found by control_api_fuzz)
  expect("/api/fault", "{\x87vehicle\": 0\xfe}", 400, "JSON");
  expect("/api/fault", R"({"vehicle": 0, "fault": "thrust_loss", "motor": 7})", 400, "motor");
  expect("/api/fault", R"({"vehicle": 0, "fault": "baro_drift", "rate": 1})", 400, "rate");
  expect("/api/drive", R"({"object": "crate"})", 409, "not driven");
  expect("/api/drive", R"({"object": "boat"})", 404, "no such object");
  expect("/api/drive", R"({"object": "cart", "v_north": 500})", 400, "'v_north'");
  expect("/api/teleport", "{}", 404, "no such endpoint");
}

TEST(ControlApi, ReadOnlyRefusesEveryCommand) {
  RunningCore rc;
  ControlApi api(*rc.core, true);
  const ApiResponse r = api.post("/api/sim", R"({"action": "pause"})");
  EXPECT_EQ(r.status, 403);
  EXPECT_NE(r.body.find("read-only"), std::string::npos);
  EXPECT_FALSE(rc.alpha().control().paused.load());
}

TEST(ControlApi, PauseHoldsSimTimeStepRunsItAndResumeGoesOn) {
  RunningCore rc;
  ControlApi api(*rc.core, false);
  ASSERT_TRUE(rc.wait_for([&] { return rc.alpha().view().sim_time_us > 200000; }));
  ASSERT_EQ(api.post("/api/sim", R"({"action": "pause"})").status, 200);
  ASSERT_TRUE(rc.wait_for([&] { return rc.alpha().view().paused; }));
  const std::uint64_t held = rc.alpha().view().sim_time_us;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(rc.alpha().view().sim_time_us, held) << "sim time moved while paused";
  // a step of 0.2 s of sim time, then held again
  ASSERT_EQ(api.post("/api/sim", R"({"action": "step", "seconds": 0.2})").status, 200);
  ASSERT_TRUE(rc.wait_for([&] { return rc.alpha().view().sim_time_us >= held + 200000; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::uint64_t after_step = rc.alpha().view().sim_time_us;
  EXPECT_GE(after_step, held + 200000);
  EXPECT_LE(after_step, held + 200000 + 8000) << "ran past the step";
  ASSERT_EQ(api.post("/api/sim", R"({"action": "resume"})").status, 200);
  ASSERT_TRUE(rc.wait_for([&] { return rc.alpha().view().sim_time_us > after_step + 200000; }));
  EXPECT_FALSE(rc.alpha().view().paused);
}

TEST(ControlApi, PauseIsRefusedWhenTheAutopilotKeepsItsOwnClock) {
  RunningCore rc(testing::web_test_yaml("board-driven"));
  ControlApi api(*rc.core, false);
  const ApiResponse r = api.post("/api/sim", R"({"action": "pause"})");
  EXPECT_EQ(r.status, 409);
  EXPECT_NE(r.body.find("not in lockstep"), std::string::npos);
}

TEST(ControlApi, FaultsReachTheSession) {
  RunningCore rc;
  ControlApi api(*rc.core, false);
  runtime::VehicleSession& s = rc.alpha();
  EXPECT_EQ(api.post("/api/fault", R"({"vehicle": "alpha", "fault": "gps_loss"})").status, 200);
  ASSERT_TRUE(rc.wait_for([&] { return s.stats().gps_dropped > 3; })) << "HIL_GPS still sent";
  EXPECT_EQ(api.post("/api/fault", R"({"vehicle": 0, "fault": "gps_loss", "on": false})").status, 200);
  const std::uint64_t dropped = s.stats().gps_dropped;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(s.stats().gps_dropped, dropped) << "GPS still lost after it came back";

  EXPECT_EQ(api.post("/api/fault", R"({"vehicle": 0, "fault": "motor_failure", "motor": 2})").status, 200);
  EXPECT_EQ(s.control().failed_motors.load(), 2u);
  EXPECT_EQ(api.post("/api/fault", R"({"vehicle": 0, "fault": "sensor_noise", "scale": 10})").status, 200);
  EXPECT_FLOAT_EQ(s.control().noise_scale.load(), 10.0f);
  EXPECT_EQ(api.post("/api/fault", R"({"vehicle": 0, "fault": "link_cut", "seconds": 2})").status, 200);
  EXPECT_GT(s.control().link_cut_until_ns.load(), 0);
  // a gust from the west (blowing east) reaches the vehicle's wind
  EXPECT_EQ(api.post("/api/fault",
                     R"({"vehicle": 0, "fault": "wind_gust", "speed_m_s": 6, "direction_deg": 90, "duration_s": 1})")
                .status,
            200);
  ASSERT_TRUE(rc.wait_for([&] { return s.view().wind_ned_m_s[1] > 5.0f; })) << "no gust felt";
  EXPECT_EQ(api.post("/api/fault", R"({"vehicle": 0, "fault": "clear"})").status, 200);
  EXPECT_EQ(s.control().failed_motors.load(), 0u);
  EXPECT_FLOAT_EQ(s.control().noise_scale.load(), 1.0f);
  EXPECT_EQ(s.control().link_cut_until_ns.load(), 0);
}

// the scenario's fault kinds, asked for at run time: on the session's sim clock from now
TEST(ControlApi, ScheduledKindsStartNowAndClearEndsThem) {
  RunningCore rc;
  ControlApi api(*rc.core, false);
  runtime::VehicleSession& s = rc.alpha();
  const ApiResponse r = api.post("/api/fault", R"({"vehicle": 0, "fault": "wind_shift", "wind_m_s": [0, 7, 0]})");
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_NE(body_of(r)["message"].get<std::string>().find("wind_shift until cleared"), std::string::npos) << r.body;
  ASSERT_TRUE(rc.wait_for([&] { return s.view().wind_ned_m_s[1] > 6.0f; })) << "no wind shift felt";
  EXPECT_EQ(s.stats().faults_started, 1u);
  EXPECT_EQ(api.post("/api/fault", R"({"vehicle": 0, "fault": "clear"})").status, 200);
  ASSERT_TRUE(rc.wait_for([&] { return s.view().wind_ned_m_s[1] < 3.0f; })) << "the shift outlived clear";
  // one that ends by itself
  EXPECT_EQ(
      api.post("/api/fault", R"({"vehicle": 0, "fault": "wind_shift", "wind_m_s": [0, 7, 0], "for": 0.2})").status,
      200);
  ASSERT_TRUE(rc.wait_for([&] { return s.stats().faults_started == 2; }));
  ASSERT_TRUE(rc.wait_for([&] { return s.view().wind_ned_m_s[1] < 3.0f; })) << "still shifted after its 0.2 s";
}

// a vehicle's STATUSTEXT is whatever bytes it sent: the page's state stays valid JSON
TEST(ViewModel, StatusTextsThatAreNotUtf8StayValidJson) {
  RunningCore rc;
  ViewModel vm(*rc.core);
  mavlink::Statustext st;
  st.severity = 4;
  const char bad[] = "Battery \xff\xfe low";
  std::memcpy(st.text.data(), bad, sizeof bad - 1);
  rc.core->telemetry().observe(mavlink::pack(st, 1, 1, 0), io::monotonic_now_ns());
  std::string state;
  ASSERT_TRUE(rc.wait_for([&] {
    state = vm.state_json();
    return state.find("Battery") != std::string::npos;
  })) << state;
  const json j = json::parse(state, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << state;
  EXPECT_EQ(j["texts"].back()["text"].get<std::string>(), "Battery \xEF\xBF\xBD\xEF\xBF\xBD low");
}

TEST(ControlApi, DriveMovesTheObjectByItsCommandedVelocity) {
  RunningCore rc;
  ControlApi api(*rc.core, false);
  const world::World& w = *rc.core->world();
  const int cart = w.object_index("cart");
  ASSERT_GE(cart, 0);
  const Vec3 start = w.object_pose(static_cast<std::size_t>(cart), 0).p_ned_m;
  // 2 m/s east for 0.4 s of the API's ticks (a tick every 20 ms, as the server's timer)
  ASSERT_EQ(api.post("/api/drive", R"({"object": "cart", "v_east": 2.0})").status, 200);
  const double t0 = rc.core->elapsed_s();
  for (int i = 0; i <= 20; ++i) api.tick(t0 + 0.02 * i);
  const Vec3 moved = w.object_pose(static_cast<std::size_t>(cart), 0).p_ned_m - start;
  EXPECT_NEAR(moved.y(), 0.8, 1e-6);
  EXPECT_NEAR(moved.x(), 0.0, 1e-9);
  // the command lapses after 0.5 s: no more motion
  for (int i = 21; i <= 60; ++i) api.tick(t0 + 0.02 * i);
  const Vec3 later = w.object_pose(static_cast<std::size_t>(cart), 0).p_ned_m - start;
  EXPECT_NEAR(later.y(), 1.0, 0.05);
}

}  // namespace
}  // namespace hilsim::web
