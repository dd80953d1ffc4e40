#include "autopilot/airframe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/config.h"

namespace hilsim::autopilot {
namespace {

const std::vector<std::string> kShipped = {HILSIM_SOURCE_DIR "/airframes"};

TEST(AirframeTest, ThrustCurveIsQuadraticInRotorSpeed) {
  const Airframe a = Airframe::quad_x();
  // F = F_max (r + (1 - r) u)^2 with r = 0.15: the x500's 150 + 850 u rad/s of 1000
  for (double u : {0.0, 0.2, 0.5, 0.73, 1.0}) {
    const double speed = 0.15 + 0.85 * u;
    const double f = 8.55 * speed * speed;
    EXPECT_NEAR(a.thrust_from_command(u), f, 1e-12);
    EXPECT_NEAR(a.command_from_thrust(f), u, 1e-9);
  }
  EXPECT_DOUBLE_EQ(a.command_from_thrust(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(a.command_from_thrust(100.0), 1.0);
  EXPECT_NEAR(a.command_for_normalised_thrust(1.0), 1.0, 1e-12);
  EXPECT_NEAR(a.max_collective_thrust_n(), 4 * 8.55, 1e-12);
}

TEST(AirframeTest, LoadsTheShippedAirframesByIdNameOrStem) {
  const Airframe x500 = load_airframe("x500", kShipped);
  EXPECT_EQ(x500.id, 4001);
  ASSERT_EQ(x500.rotor_count(), 4);
  EXPECT_NEAR(x500.hover_thrust, 0.59, 1e-12);
  // M1 front-right CCW, M3 front-left CW
  EXPECT_GT(x500.rotors[0].position_body_m.x(), 0.0);
  EXPECT_GT(x500.rotors[0].position_body_m.y(), 0.0);
  EXPECT_EQ(x500.rotors[0].spin, 1);
  EXPECT_LT(x500.rotors[2].position_body_m.y(), 0.0);
  EXPECT_EQ(x500.rotors[2].spin, -1);
  EXPECT_EQ(load_airframe("4001", kShipped).name, "x500");
  EXPECT_EQ(load_airframe("4001_x500", kShipped).name, "x500");
  EXPECT_EQ(load_airframe("10016", kShipped).name, "iris");
  const Airframe hexa = load_airframe("6001", kShipped);
  EXPECT_EQ(hexa.rotor_count(), 6);
  EXPECT_THROW(load_airframe("rover", kShipped), ConfigError);
  try {
    load_airframe("no_such_airframe", kShipped);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("HILSIM_AIRFRAME_PATH"), std::string::npos);
  }
}

TEST(AirframeTest, BuiltInHexaMatchesTheShippedFile) {
  const Airframe shipped = load_airframe("hexa", kShipped);
  const Airframe built = Airframe::hexa_x();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR((shipped.rotors[i].position_body_m - built.rotors[i].position_body_m).norm(), 0.0, 1e-5) << i;
    EXPECT_EQ(shipped.rotors[i].spin, built.rotors[i].spin) << i;
  }
}

TEST(AirframeTest, BadFilesNameTheFileAndTheKey) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hilsim_airframe_test";
  std::filesystem::create_directories(dir);
  const std::string good = std::string(HILSIM_SOURCE_DIR) + "/airframes/4001_x500.yaml";
  std::ifstream in(good);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto error_for = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    const std::string path = (dir / "9999_bad.yaml").string();
    std::ofstream(path) << t;
    try {
      load_airframe(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_for("spin: ccw}    # 1", "spin: up}    # 1").find("spin"), std::string::npos);
  EXPECT_NE(error_for("max_thrust_n: 8.55", "max_thrust_n: -1").find("motors.max_thrust_n"), std::string::npos);
  EXPECT_NE(error_for("MPC_THR_HOVER: 0.59", "MPC_THR_HOVER: 1.5").find("MPC_THR_HOVER"), std::string::npos);
  EXPECT_NE(error_for("rate_loop_inertia", "rate_loop_inertiaa").find("rate_loop_inertiaa"), std::string::npos);
  const std::string three = error_for("    - {position_m: [-0.174, 0.174, 0.0], spin: cw}    # 4 rear-right\n", "");
  EXPECT_NE(three.find("9999_bad.yaml"), std::string::npos) << three;
  EXPECT_NE(three.find("4 to 12 rotors"), std::string::npos) << three;
  std::filesystem::remove_all(dir);
}

TEST(AirframeTest, ValidateNamesTheProblem) {
  Airframe a = Airframe::quad_x();
  a.rotors.pop_back();
  try {
    a.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4 to 12 rotors"), std::string::npos);
  }
  a = Airframe::quad_x();
  a.idle_speed_ratio = 0.95;
  EXPECT_THROW(a.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace hilsim::autopilot
