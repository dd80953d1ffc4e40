#include "sim/model_preset.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "sim/c_model.h"

namespace hilsim::sim {
namespace {

namespace fs = std::filesystem;

const std::string kPresetDir = std::string(HILSIM_SOURCE_DIR) + "/models/presets";

// a scratch directory per test, removed afterwards
class PresetFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hilsim_preset_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  // the x500 preset with one line replaced
  std::string x500_with(const std::string& from, const std::string& to) {
    std::ifstream in(kPresetDir + "/x500.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return write("broken.yaml", text);
  }
  fs::path dir_;
};

TEST(ModelPreset, LoadsEachShippedPresetByName) {
  const std::vector<std::string> dirs = {kPresetDir};
  struct Expect {
    const char* name;
    int actuators;
  };
  for (const Expect& e : {Expect{"x500", 4}, Expect{"iris", 4}, Expect{"hexa", 6}, Expect{"rover", 2}}) {
    const auto model = load_model(e.name, dirs);
    ASSERT_NE(model, nullptr);
    EXPECT_EQ(model->name(), e.name);
    EXPECT_EQ(model->actuator_count(), e.actuators) << e.name;
    EXPECT_GT(model->ground_clearance_m(), 0.0) << e.name;
  }
}

TEST(ModelPreset, DefaultSearchPathFindsTheShippedPresets) {
  // ctest runs with HILSIM_DATA_DIR at the build tree's share/hilsim, whose
  // presets entry links to the source tree's models/presets
  const auto dirs = default_model_search_path();
  ASSERT_FALSE(dirs.empty());
  EXPECT_TRUE(fs::equivalent(fs::path(dirs.front()), fs::path(kPresetDir))) << dirs.front();
  EXPECT_EQ(load_model("x500")->name(), "x500");
}

TEST(ModelPreset, X500MatchesThePx4Table) {
  const MultirotorParams p = read_multirotor_params(ConfigNode::load_file(kPresetDir + "/x500.yaml"));
  EXPECT_DOUBLE_EQ(p.body.mass_kg, 2.064);
  EXPECT_DOUBLE_EQ(p.body.inertia_body_kg_m2(0, 0), 0.02167);
  EXPECT_DOUBLE_EQ(p.body.inertia_body_kg_m2(2, 2), 0.04);
  EXPECT_DOUBLE_EQ(p.motor.thrust_coefficient_n_s2, 8.54858e-6);
  EXPECT_DOUBLE_EQ(p.motor.moment_coefficient_m, 0.016);
  EXPECT_DOUBLE_EQ(p.motor.omega_min_rad_s, 150.0);
  EXPECT_DOUBLE_EQ(p.motor.omega_max_rad_s, 1000.0);
  EXPECT_DOUBLE_EQ(p.motor.time_constant_up_s, 0.0125);
  EXPECT_DOUBLE_EQ(p.motor.time_constant_down_s, 0.025);
  EXPECT_DOUBLE_EQ(p.motor.rotor_drag_coefficient, 8.06e-5);
  ASSERT_EQ(p.rotors.size(), 4u);
  // PX4 quad-X: M1 front-right CCW, M2 rear-left CCW, M3 front-left CW, M4 rear-right CW
  EXPECT_EQ(p.rotors[0].position_body_m, Vec3(0.174, 0.174, 0));
  EXPECT_EQ(p.rotors[1].position_body_m, Vec3(-0.174, -0.174, 0));
  EXPECT_EQ(p.rotors[2].position_body_m, Vec3(0.174, -0.174, 0));
  EXPECT_EQ(p.rotors[3].position_body_m, Vec3(-0.174, 0.174, 0));
  EXPECT_EQ(p.rotors[0].spin, RotorParams::kSpinCcw);
  EXPECT_EQ(p.rotors[1].spin, RotorParams::kSpinCcw);
  EXPECT_EQ(p.rotors[2].spin, RotorParams::kSpinCw);
  EXPECT_EQ(p.rotors[3].spin, RotorParams::kSpinCw);
  EXPECT_FALSE(p.battery.enabled);
}

// the iris is what PX4's none_iris airframe (10016) assumes: its CA_ROTORn
// geometry and KM, thrust linear in the command (THR_MDL_FAC 0) and a hover
// at MPC_THR_HOVER's default 0.5 at PX4's default home altitude
TEST(ModelPreset, IrisMatchesPx4sNoneIrisAirframe) {
  const MultirotorParams p = read_multirotor_params(ConfigNode::load_file(kPresetDir + "/iris.yaml"));
  EXPECT_DOUBLE_EQ(p.body.mass_kg, 1.535);
  EXPECT_DOUBLE_EQ(p.body.inertia_body_kg_m2(2, 2), 0.055225);
  EXPECT_DOUBLE_EQ(p.motor.moment_coefficient_m, 0.05);
  EXPECT_DOUBLE_EQ(p.motor.thrust_model_factor, 0.0);
  ASSERT_EQ(p.rotors.size(), 4u);
  EXPECT_EQ(p.rotors[0].position_body_m, Vec3(0.1515, 0.245, 0));  // CA_ROTOR0_PX/PY
  EXPECT_EQ(p.rotors[1].position_body_m, Vec3(-0.1515, -0.1875, 0));  // CA_ROTOR1_PX/PY
  // thrust linear in the command: half the command, half the full thrust
  const Multirotor m(p);
  const double w_half = m.commanded_omega_rad_s(0.5, true), w_full = m.commanded_omega_rad_s(1.0, true);
  EXPECT_NEAR(w_half * w_half / (w_full * w_full), 0.5, 1e-12);
  // hover command at 488 m (ISA density 1.1686 kg/m^3): 0.50
  const double sigma = 1.16863 / p.reference_density_kg_m3;
  const double f_full = 4.0 * sigma * p.motor.thrust_coefficient_n_s2 * w_full * w_full;
  EXPECT_NEAR(p.body.mass_kg * kStandardGravity / f_full, 0.50, 0.005);
}

TEST(ModelPreset, ThrustModelFactorIsValidated) {
  const std::string text =
      "type: multirotor\nname: t\nmass_kg: 1\ninertia_kg_m2: [0.01, 0.01, 0.02]\n"
      "motor: {thrust_coefficient_n_s2: 1e-5, omega_max_rad_s: 1000, thrust_model_factor: 1.5}\n"
      "rotors:\n  - {position_m: [0.1, 0.1, 0], spin: ccw}\n  - {position_m: [-0.1, -0.1, 0], spin: ccw}\n"
      "  - {position_m: [0.1, -0.1, 0], spin: cw}\n  - {position_m: [-0.1, 0.1, 0], spin: cw}\n";
  try {
    read_multirotor_params(ConfigNode::load_string(text, "t.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("motor.thrust_model_factor"), std::string::npos) << e.what();
  }
}

TEST(ModelPreset, HexaFollowsPx4HexXOrderAndBalances) {
  const auto model = load_model(kPresetDir + "/hexa.yaml");
  auto* hexa = dynamic_cast<Multirotor*>(model.get());
  ASSERT_NE(hexa, nullptr);
  const MultirotorParams& p = hexa->params();
  ASSERT_EQ(p.rotors.size(), 6u);
  // PX4 hex-X: 1 right CW, 2 left CCW, 3 front-left CW, 4 rear-right CCW, 5 front-right CCW, 6 rear-left CW
  const int spins[6] = {-1, 1, -1, 1, 1, -1};
  const double bearings_deg[6] = {90, -90, -30, 150, 30, -150};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(p.rotors[i].spin, spins[i]) << i;
    const Vec3& r = p.rotors[i].position_body_m;
    EXPECT_NEAR(std::atan2(r.y(), r.x()) * kRadToDeg, bearings_deg[i], 1e-3) << i;
    EXPECT_NEAR(r.head<2>().norm(), 0.275, 1e-5) << i;
  }
  // equal rotor speeds: no net torque
  std::array<double, MultirotorParams::kMaxRotors> w{};
  for (int i = 0; i < 6; ++i) w[static_cast<std::size_t>(i)] = 700;
  RigidBodyState x;
  x.p_ned_m = Vec3(0, 0, -10);
  EXPECT_LT(hexa->wrench(x, w, {}, {}).torque_body_n_m.norm(), 1e-5);
  // motor 1 (right) up: rolls left; it spins CW: yaws left
  w[0] = 750;
  const Vec3 tau = hexa->wrench(x, w, {}, {}).torque_body_n_m;
  EXPECT_LT(tau.x(), 0.0);
  EXPECT_NEAR(tau.y(), 0.0, 1e-5);
  EXPECT_LT(tau.z(), 0.0);
}

TEST_F(PresetFiles, BadValueNamesFileKeyAndRange) {
  const std::string path = x500_with("mass_kg: 2.064", "mass_kg: -2.0");
  try {
    load_model(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("broken.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("mass_kg"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[0.001, 10000]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-2"), std::string::npos) << msg;
  }
}

TEST_F(PresetFiles, NestedBadValueAndTyposAreCaught) {
  auto message = [&](const std::string& path) {
    try {
      load_model(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string msg = message(x500_with("time_constant_up_s: 0.0125", "time_constant_up_s: 50"));
  EXPECT_NE(msg.find("motor.time_constant_up_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0.0001, 10]"), std::string::npos) << msg;
  msg = message(x500_with("spin: cw}", "spin: clockwise}"));
  EXPECT_NE(msg.find("rotors[2].spin"), std::string::npos) << msg;
  EXPECT_NE(msg.find("{ccw, cw}"), std::string::npos) << msg;
  msg = message(x500_with("mass_kg:", "mass_kgs:"));
  EXPECT_NE(msg.find("mass_kgs"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  msg = message(x500_with("omega_max_rad_s: 1000.0", "omega_max_rad_s: 120.0"));
  EXPECT_NE(msg.find("motor.omega_max_rad_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("omega_min_rad_s"), std::string::npos) << msg;
  msg = message(x500_with("inertia_kg_m2: [0.02167, 0.02167, 0.04]", "inertia_kg_m2: [0.01, 0.01, 0.04]"));
  EXPECT_NE(msg.find("broken.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("I1 + I2 >= I3"), std::string::npos) << msg;
  msg = message(write("notype.yaml", "name: x\n"));
  EXPECT_NE(msg.find("'type'"), std::string::npos) << msg;
}

TEST_F(PresetFiles, MissingPresetListsTheSearchPath) {
  try {
    load_model("no_such_vehicle", {dir_.string(), kPresetDir});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no_such_vehicle"), std::string::npos) << msg;
    EXPECT_NE(msg.find(dir_.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(kPresetDir), std::string::npos) << msg;
  }
  EXPECT_THROW(load_model(dir_.string() + "/absent.yaml"), ConfigError);
}

TEST_F(PresetFiles, ModelPathEnvironmentVariableComesFirst) {
  write("x500.yaml", "type: rover\nname: shadow\ntrack_width_m: 0.5\nwheel_radius_m: 0.1\nmax_speed_m_s: 3\n");
  ::setenv("HILSIM_MODEL_PATH", ("/nonexistent:" + dir_.string()).c_str(), 1);
  const auto dirs = default_model_search_path();
  const auto model = load_model("x500");
  ::unsetenv("HILSIM_MODEL_PATH");
  ASSERT_GE(dirs.size(), 3u);
  EXPECT_EQ(dirs[0], "/nonexistent");
  EXPECT_EQ(model->name(), "shadow");
  EXPECT_NE(dynamic_cast<Rover*>(model.get()), nullptr);
}

TEST_F(PresetFiles, NameDefaultsToTheFileName) {
  const std::string path =
      write("my_rover.yaml", "type: rover\ntrack_width_m: 0.5\nwheel_radius_m: 0.1\nmax_speed_m_s: 3\n");
  EXPECT_EQ(load_model(path)->name(), "my_rover");
}

// the test programs live in build/src/...: the example plug-in's directory is allowed through the variable
struct PluginPath {
  explicit PluginPath(const std::string& dir) { setenv("HILSIM_PLUGIN_PATH", dir.c_str(), 1); }
  ~PluginPath() { unsetenv("HILSIM_PLUGIN_PATH"); }
};

TEST_F(PresetFiles, ACModelLoadsOnlyFromAPluginDirectory) {
  // a copy of the example plug-in beside the preset: not a plug-in directory
  const fs::path copy = fs::path(dir_) / "sneaky.so";
  fs::copy_file(HILSIM_C_QUADROTOR_SO, copy, fs::copy_options::overwrite_existing);
  const std::string path = write("sneaky.yaml", "type: c_model\nlibrary: sneaky.so\n");
  try {
    load_model(path);
    FAIL() << "a library outside the plug-in directories was loaded";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("sneaky.yaml:2:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("is not in a plug-in directory"), std::string::npos) << msg;
    EXPECT_NE(msg.find("HILSIM_PLUGIN_PATH"), std::string::npos) << msg;
  }
  // the user says the directory is theirs: it loads
  const PluginPath allow(dir_.string());
  EXPECT_EQ(load_model(path)->name(), "c_quadrotor");
  // a path that climbs out of an allowed directory is still outside
  const fs::path other = fs::path(dir_) / "sub";
  fs::create_directories(other);
  const PluginPath allow_sub(other.string());
  const std::string climb = write("climb.yaml", "type: c_model\nlibrary: sub/../sneaky.so\n");
  EXPECT_THROW(load_model(climb), ConfigError);
}

TEST_F(PresetFiles, CModelPresetLoadsTheLibraryWithParameters) {
  const PluginPath allow(fs::path(HILSIM_C_QUADROTOR_SO).parent_path().string());
  const std::string path = write("cquad.yaml", std::string("type: c_model\nlibrary: ") + HILSIM_C_QUADROTOR_SO +
                                                   "\nparameters:\n  mass_kg: 1.5\n");
  const auto model = load_model(path);
  EXPECT_EQ(model->name(), "c_quadrotor");
  EXPECT_EQ(model->actuator_count(), 4);
  EXPECT_DOUBLE_EQ(model->sample_time_s(), 0.001);
  const std::string bad = write("cbad.yaml", std::string("type: c_model\nlibrary: ") + HILSIM_C_QUADROTOR_SO +
                                                 "\nparameters:\n  wingspan_m: 1.5\n");
  try {
    load_model(bad);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cbad.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("wingspan_m"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace hilsim::sim
