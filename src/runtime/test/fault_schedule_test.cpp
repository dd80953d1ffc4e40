#include "runtime/fault_schedule.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include <string>
#include <vector>

#include "runtime/scenario.h"

namespace hilsim::runtime {
namespace {

// the message a scenario is refused with ("" when it loads)
std::string scenario_error(const std::string& text, const std::string& file = "i.yaml") {
  try {
    parse_scenario(text, file);
  } catch (const ConfigError& e) {
    return std::string(e.what());
  }
  return std::string();
}

FaultSpec parse(const std::string& yaml, bool require_at = true, int motors = 4) {
  return parse_fault(ConfigNode::load_string(yaml, "faults.yaml"), require_at, -1, motors);
}

std::string error_of(const std::string& yaml, int motors = 4) {
  try {
    parse(yaml, true, motors);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultSchedule, ParsesEachKindWithItsKeys) {
  FaultSpec f = parse("{fault: gps_jump, at: 12.5, for: 4, offset_m: [0, 30, 0]}");
  EXPECT_EQ(f.kind, FaultKind::kGpsJump);
  EXPECT_DOUBLE_EQ(f.at_s, 12.5);
  EXPECT_DOUBLE_EQ(f.duration_s, 4);
  EXPECT_EQ(f.vector, Vec3(0, 30, 0));
  f = parse("{fault: thrust_loss, at: 1, motor: 3, scale: 0.4}");
  EXPECT_EQ(f.motor, 2);
  EXPECT_DOUBLE_EQ(f.value, 0.4);
  f = parse("{fault: imu_bias, at: 1, gyro_deg_s: [0, 0, 5.729577951308232]}");
  EXPECT_NEAR(f.vector2.z(), 0.1, 1e-12);
  f = parse("{fault: wind_gust, at: 1}");
  EXPECT_DOUBLE_EQ(f.duration_s, 3) << "a gust has a length";
  f = parse("{fault: link_cut}", false);
  EXPECT_DOUBLE_EQ(f.at_s, -1) << "a run-time request starts when the session takes it";
}

TEST(FaultSchedule, RejectsBadEntriesNamingTheKey) {
  EXPECT_NE(error_of("{fault: gps_drop, at: 1}").find("unknown fault 'gps_drop'"), std::string::npos);
  EXPECT_NE(error_of("{fault: gps_loss, at: 1}").size(), 1u);
  EXPECT_EQ(error_of("{fault: gps_loss, at: 1}"), "");
  EXPECT_NE(error_of("{fault: gps_loss}").find("'at'"), std::string::npos);
  EXPECT_NE(error_of("{fault: gps_loss, at: -2}").find("at"), std::string::npos);
  EXPECT_NE(error_of("{fault: motor_failure, at: 1}").find("motor"), std::string::npos);
  EXPECT_NE(error_of("{fault: motor_failure, at: 1, motor: 5}").find("motor"), std::string::npos);
  EXPECT_NE(error_of("{fault: thrust_loss, at: 1, motor: 1, scale: 2}").find("scale"), std::string::npos);
  EXPECT_NE(error_of("{fault: gps_loss, at: 1, offset_m: [1, 2, 3]}").find("offset_m"), std::string::npos)
      << "a key of another kind is a typo";
  EXPECT_NE(error_of("{fault: imu_bias, at: 1}").find("accel_m_s2 or gyro_deg_s"), std::string::npos);
  EXPECT_NE(error_of("{fault: gps_jump, at: 1, offset_m: [1, 2]}").find("offset_m"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("expected a map"), std::string::npos);
}

TEST(FaultSchedule, FaultsBeginAndEndOnTheSimClockAndCombine) {
  std::vector<FaultSpec> list;
  list.push_back(parse("{fault: gps_loss, at: 2, for: 3}"));
  list.push_back(parse("{fault: sensor_noise, at: 1, scale: 10}"));
  list.push_back(parse("{fault: sensor_noise, at: 4, scale: 2, for: 1}"));
  list.push_back(parse("{fault: thrust_loss, at: 3, motor: 2, scale: 0.7}"));
  list.push_back(parse("{fault: thrust_loss, at: 3.5, motor: 2, scale: 0.5, for: 1}"));
  list.push_back(parse("{fault: wind_gust, at: 4.5, wind_m_s: [0, 6, 0], for: 2}"));
  FaultSchedule s(list);
  std::vector<std::string> edges;
  auto step_to = [&](double t) {
    return s.advance(s_to_ns(t), [&](const FaultSpec& f, bool started) {
      edges.push_back(std::string(to_string(f.kind)) + (started ? "+" : "-"));
    });
  };
  EXPECT_FALSE(step_to(0.5));
  EXPECT_TRUE(step_to(1.0));
  EXPECT_DOUBLE_EQ(s.state().noise_scale, 10);
  EXPECT_FALSE(s.state().gps_lost);
  EXPECT_FALSE(step_to(1.5));
  EXPECT_TRUE(step_to(2.0));
  EXPECT_TRUE(s.state().gps_lost);
  step_to(3.6);
  EXPECT_DOUBLE_EQ(s.state().thrust_scale[1], 0.5) << "the weakest scale of a motor wins";
  step_to(4.2);
  EXPECT_DOUBLE_EQ(s.state().noise_scale, 20) << "noise scales multiply";
  for (double t = 4.3; t < 5.05; t += 0.1) step_to(t);
  EXPECT_FALSE(s.state().gps_lost) << "ended after its 3 s";
  EXPECT_DOUBLE_EQ(s.state().thrust_scale[1], 0.7);
  EXPECT_DOUBLE_EQ(s.state().noise_scale, 10);
  const std::vector<std::string> want = {"sensor_noise+", "gps_loss+",  "thrust_loss+", "thrust_loss+", "sensor_noise+",
                                         "thrust_loss-",  "wind_gust+", "gps_loss-",    "sensor_noise-"};
  EXPECT_EQ(edges, want);
  // a request at run time, then clear: every active fault ends, none comes back
  FaultSpec cut = parse("{fault: link_cut, at: 5.5}");
  s.add(cut);
  step_to(5.5);
  EXPECT_TRUE(s.state().link_cut);
  s.clear_active(6.0);
  EXPECT_FALSE(s.state().link_cut);
  EXPECT_DOUBLE_EQ(s.state().noise_scale, 1);
  EXPECT_FALSE(step_to(100));
}

TEST(FaultSchedule, SameScheduleSameEdgesWhateverTheStepping) {
  // deterministic on the sim clock: a fault begins at the first step at or after its time
  std::vector<FaultSpec> list = {parse("{fault: baro_stuck, at: 0.01, for: 0.02}")};
  for (const TimeNs dt : {kNsPerMs, 4 * kNsPerMs}) {
    FaultSchedule s(list);
    TimeNs began = -1, ended = -1;
    for (TimeNs t = 0; t < 100 * kNsPerMs; t += dt)
      s.advance(t, [&](const FaultSpec&, bool started) { (started ? began : ended) = t; });
    EXPECT_EQ(began, 12 * kNsPerMs - (dt == kNsPerMs ? 2 * kNsPerMs : 0));
    EXPECT_EQ(ended, 32 * kNsPerMs - (dt == kNsPerMs ? 2 * kNsPerMs : 0));
  }
}

TEST(Scenario, FaultsGoToTheirVehicles) {
  const std::string yaml = R"(
vehicles:
  - {name: a, link: {kind: none}}
  - {name: b, link: {kind: none}}
faults:
  - {vehicle: b, at: 10, fault: gps_loss, for: 5}
  - {vehicle: all, at: 20, fault: wind_gust}
)";
  const Scenario sc = parse_scenario(yaml, "f.yaml");
  ASSERT_EQ(sc.vehicles.size(), 2u);
  EXPECT_EQ(sc.vehicles[0].faults.size(), 1u);
  ASSERT_EQ(sc.vehicles[1].faults.size(), 2u);
  EXPECT_EQ(sc.vehicles[1].faults[0].kind, FaultKind::kGpsLoss);
  const std::string two = "vehicles:\n  - {name: a, link: {kind: none}}\n  - {name: b, link: {kind: none}}\n";
  EXPECT_NE(scenario_error(two + "faults:\n  - {at: 1, fault: gps_loss}\n").find("which vehicle"), std::string::npos);
  EXPECT_NE(scenario_error(two + "faults:\n  - {vehicle: c, at: 1, fault: gps_loss}\n").find("no vehicle named 'c'"),
            std::string::npos);
  EXPECT_NE(
      scenario_error(two + "faults:\n  - {vehicle: a, at: 1, fault: gps_loss}\n  - {vehicle: a, at: 1}\n", "f.yaml")
          .find("f.yaml:6:5: key 'faults[1]': missing required key 'fault'"),
      std::string::npos)
      << "the error names the file and line";
  const std::string one = "vehicles:\n  - {name: a, link: {kind: none}}\nfaults:\n  - {at: 1, fault: mag_stuck}\n";
  EXPECT_EQ(parse_scenario(one, "f.yaml").vehicles[0].faults.size(), 1u);
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

TEST(Scenario, ImpairedEndpointsAndCompanions) {
  const std::string yaml = R"(
scenario: {seed: 9}
vehicles:
  - {name: a, companion: {endpoint: "udp:127.0.0.1:14540", impair: {loss_pct: 2, direction: out}}}
ground_stations:
  - udp:127.0.0.1:14550
  - {endpoint: "udp:127.0.0.1:14551", impair: {loss_pct: 5, latency_ms: 40, jitter_ms: 10, rate_kbps: 57.6}}
)";
  const Scenario sc = parse_scenario(yaml, "i.yaml");
  ASSERT_EQ(sc.ground_stations.size(), 2u);
  EXPECT_FALSE(sc.ground_stations[0].impair.in.any());
  const LinkImpairments& g = sc.ground_stations[1].impair;
  EXPECT_EQ(sc.ground_stations[1].spec, "udp:127.0.0.1:14551");
  EXPECT_DOUBLE_EQ(g.in.loss_pct, 5);
  EXPECT_DOUBLE_EQ(g.out.latency_ms, 40);
  EXPECT_DOUBLE_EQ(g.out.rate_kbps, 57.6);
  EXPECT_NE(g.in.seed, g.out.seed) << "the two ways lose different frames";
  EXPECT_EQ(sc.vehicles[0].companion, "udp:127.0.0.1:14540");
  EXPECT_FALSE(sc.vehicles[0].companion_impair.in.any());
  EXPECT_DOUBLE_EQ(sc.vehicles[0].companion_impair.out.loss_pct, 2);
  const std::string v = "vehicles:\n  - {name: a}\n";
  EXPECT_NE(scenario_error(v + "ground_stations: [{endpoint: \"udp:127.0.0.1:1\", impair: {loss: 5}}]\n").find("loss"),
            std::string::npos);
  EXPECT_NE(scenario_error(v + "ground_stations: [{endpoint: \"udp:127.0.0.1:1\", impair: {loss_pct: 101}}]\n")
                .find("loss_pct"),
            std::string::npos);
  EXPECT_NE(scenario_error(v + "ground_stations: [{impair: {loss_pct: 1}}]\n").find("endpoint"), std::string::npos);
}

}  // namespace
}  // namespace hilsim::runtime

namespace hilsim::runtime {
namespace {

TEST(Scenario, AnImpairedAutopilotLinkTakesDelaysInLockstepAndLossOnlyWhereNothingWaits) {
  const std::string ok = R"(
scenario: {seed: 9}
vehicles:
  - {name: a, link: {kind: px4-sitl, impair: {latency_ms: 3, jitter_ms: 1, direction: out}}}
  - {name: b, link: {kind: px4-hitl, device: /dev/ttyACM0, impair: {loss_pct: 5, latency_ms: 8}}}
  - {name: c, sync: simulator-driven, link: {kind: px4-sitl-udp, impair: {duplicate_pct: 1}}}
)";
  const Scenario sc = parse_scenario(ok, "i.yaml");
  EXPECT_FALSE(sc.vehicles[0].link.impair.in.any());
  EXPECT_DOUBLE_EQ(sc.vehicles[0].link.impair.out.latency_ms, 3);
  EXPECT_DOUBLE_EQ(sc.vehicles[1].link.impair.in.loss_pct, 5);
  EXPECT_DOUBLE_EQ(sc.vehicles[1].link.impair.out.latency_ms, 8);
  EXPECT_NE(sc.vehicles[1].link.impair.in.seed, sc.vehicles[1].link.impair.out.seed);
  EXPECT_NE(sc.vehicles[0].link.impair.out.seed, sc.vehicles[1].link.impair.out.seed) << "one seed per vehicle";
  EXPECT_DOUBLE_EQ(sc.vehicles[2].link.impair.out.duplicate_pct, 1);
  // a lost HIL_SENSOR would leave a lockstep PX4 waiting: refused, with the way out
  const std::string lockstep_loss =
      scenario_error("vehicles:\n  - {name: a, link: {kind: px4-sitl, impair: {loss_pct: 1}}}\n");
  EXPECT_NE(lockstep_loss.find("i.yaml:2"), std::string::npos) << lockstep_loss;
  EXPECT_NE(lockstep_loss.find("lockstep link would stall it"), std::string::npos) << lockstep_loss;
  EXPECT_NE(
      scenario_error("vehicles:\n  - {name: a, link: {kind: px4-sitl, impair: {reorder_pct: 1}}}\n").find("stall"),
      std::string::npos);
  EXPECT_NE(scenario_error("vehicles:\n  - {name: a, link: {kind: ardupilot-json, impair: {latency_ms: 1}}}\n")
                .find("act on MAVLink frames"),
            std::string::npos);
  EXPECT_NE(
      scenario_error("vehicles:\n  - {name: a, link: {kind: px4-sitl, impair: {latncy_ms: 1}}}\n").find("latncy_ms"),
      std::string::npos);
}

TEST(Scenario, SignedEndpointsNameTheirKeyAndABadKeyIsRefusedAtLoad) {
  const std::string dir = ::testing::TempDir() + "/hilsim_scenario_signing";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/gcs.key") << "my passphrase\n";
  ::chmod((dir + "/gcs.key").c_str(), 0600);
  std::ofstream(dir + "/open.key") << "my passphrase\n";
  ::chmod((dir + "/open.key").c_str(), 0644);
  const std::string yaml = R"(
vehicles:
  - {name: a, companion: {endpoint: "udp:127.0.0.1:14540", signing: {key_file: gcs.key}}}
ground_stations:
  - {endpoint: "udp:127.0.0.1:14550", signing: {key_file: gcs.key, sign_outgoing: true, link_id: 2}}
)";
  const Scenario sc = parse_scenario(yaml, dir + "/s.yaml");
  EXPECT_EQ(sc.ground_stations[0].signing.key_file, dir + "/gcs.key") << "relative to the scenario file";
  EXPECT_TRUE(sc.ground_stations[0].signing.require);
  EXPECT_TRUE(sc.ground_stations[0].signing.sign_outgoing);
  EXPECT_EQ(sc.ground_stations[0].signing.link_id, 2);
  EXPECT_TRUE(sc.vehicles[0].companion_signing.any());
  try {
    parse_scenario(
        "vehicles:\n  - {name: a}\nground_stations:\n  - {endpoint: \"udp:127.0.0.1:1\", signing: "
        "{key_file: open.key}}\n",
        dir + "/s.yaml");
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.yaml:4:"), std::string::npos) << m;
    EXPECT_NE(m.find("chmod 600"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace hilsim::runtime
