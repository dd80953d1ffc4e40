#include "sim/model_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "common/config.h"

namespace hilsim::sim {
namespace {

// a parsed CSV: header names and rows of numbers
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::map<std::string, std::size_t> index;

  double at(std::size_t row, const std::string& column) const {
    const auto it = index.find(column);
    EXPECT_NE(it, index.end()) << column;
    return it == index.end() ? NAN : rows.at(row).at(it->second);
  }
  const std::vector<double>& last() const { return rows.back(); }
};

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) out.push_back(field);
  return out;
}

Csv parse_csv(const std::string& text) {
  Csv csv;
  std::stringstream in(text);
  std::string line;
  std::getline(in, line);
  csv.header = split_commas(line);
  for (std::size_t i = 0; i < csv.header.size(); ++i) csv.index[csv.header[i]] = i;
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& f : split_commas(line)) row.push_back(std::stod(f));
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

Csv run(const std::vector<std::string>& args, ModelRunResult* result = nullptr) {
  std::ostringstream out;
  const ModelRunResult r = run_model(parse_model_run_args(args), out);
  if (result) *result = r;
  return parse_csv(out.str());
}

// the message of the ModelRunError that parsing or running throws ("" if none)
std::string error_of(const std::vector<std::string>& args) {
  try {
    std::ostringstream out;
    run_model(parse_model_run_args(args), out);
  } catch (const ModelRunError& e) {
    return e.what();
  }
  return "";
}

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// ISA density (troposphere) at a geometric altitude, from the ICAO constants
double isa_density(double geometric_alt_m) {
  const double r_earth = 6356766.0, h = r_earth * geometric_alt_m / (r_earth + geometric_alt_m);
  const double t = 288.15 - 0.0065 * h;
  const double exponent = 9.80665 * 0.0289644 / (8.31432 * 0.0065);
  return 1.225 * std::pow(t / 288.15, exponent - 1.0);
}

constexpr double kG = 9.80665;

TEST(ModelRun, HeaderAndOneRowPerDecimatedStep) {
  ModelRunResult r;
  const Csv csv = run({"x500", "--seconds", "2", "--rate", "250", "--decimation", "5"}, &r);
  const std::vector<std::string> expected = {"t_s",
                                             "n_m",
                                             "e_m",
                                             "d_m",
                                             "vn_m_s",
                                             "ve_m_s",
                                             "vd_m_s",
                                             "qw",
                                             "qx",
                                             "qy",
                                             "qz",
                                             "roll_deg",
                                             "pitch_deg",
                                             "yaw_deg",
                                             "p_rad_s",
                                             "q_rad_s",
                                             "r_rad_s",
                                             "on_ground",
                                             "accel_x_m_s2",
                                             "accel_y_m_s2",
                                             "accel_z_m_s2",
                                             "gyro_x_rad_s",
                                             "gyro_y_rad_s",
                                             "gyro_z_rad_s",
                                             "mag_x_gauss",
                                             "mag_y_gauss",
                                             "mag_z_gauss",
                                             "baro_pressure_hpa",
                                             "baro_temperature_c",
                                             "baro_altitude_m",
                                             "gps_lat_deg",
                                             "gps_lon_deg",
                                             "gps_alt_m",
                                             "gps_vn_m_s",
                                             "gps_ve_m_s",
                                             "gps_vd_m_s",
                                             "gps_fix",
                                             "imu_updated",
                                             "mag_updated",
                                             "baro_updated",
                                             "gps_updated"};
  EXPECT_EQ(csv.header, expected);
  EXPECT_EQ(model_run_csv_columns(), expected);
  // 2 s * 250 Hz / 5 = 100 rows, every one full
  ASSERT_EQ(csv.rows.size(), 100u);
  EXPECT_EQ(r.rows, 100u);
  EXPECT_EQ(r.steps, 500u);
  for (const auto& row : csv.rows) ASSERT_EQ(row.size(), expected.size());
  EXPECT_DOUBLE_EQ(csv.at(0, "t_s"), 0.02);
  EXPECT_DOUBLE_EQ(csv.at(99, "t_s"), 2.0);
  // resting on the ground at the default origin (488 m MSL, Zurich)
  EXPECT_EQ(csv.at(99, "on_ground"), 1.0);
  EXPECT_NEAR(csv.at(99, "accel_z_m_s2"), -kG, 0.3);
  EXPECT_NEAR(csv.at(99, "gps_lat_deg"), 47.397742, 1e-4);
  EXPECT_NEAR(csv.at(99, "gps_alt_m"), 488.0, 5.0);
  EXPECT_EQ(csv.at(99, "gps_fix"), 3.0);
  // flags since the previous row: IMU 250 Hz and mag / baro 50 Hz in every
  // 5-step row, GPS (10 Hz, every 25 steps) in every 5th row
  double imu = 0, mag = 0, baro = 0, gps = 0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    imu += csv.at(i, "imu_updated");
    mag += csv.at(i, "mag_updated");
    baro += csv.at(i, "baro_updated");
    gps += csv.at(i, "gps_updated");
  }
  EXPECT_EQ(imu, 100);
  EXPECT_EQ(mag, 100);
  EXPECT_EQ(baro, 100);
  EXPECT_EQ(gps, 20);
}

TEST(ModelRun, FreeFallMatchesHalfGTSquared) {
  // a drag-free quad: with the rotors stopped nothing but gravity acts
  const std::string preset = temp_file("dragfree_quad.yaml", R"(type: multirotor
name: dragfree
mass_kg: 1.5
inertia_kg_m2: [0.02, 0.02, 0.04]
motor: {thrust_coefficient_n_s2: 8.5e-6, omega_max_rad_s: 1000.0}
rotors:
  - {position_m: [0.2, 0.2, 0.0], spin: ccw}
  - {position_m: [-0.2, -0.2, 0.0], spin: ccw}
  - {position_m: [0.2, -0.2, 0.0], spin: cw}
  - {position_m: [-0.2, 0.2, 0.0], spin: cw}
drag: {linear_n_s_m: [0, 0, 0], quadratic_n_s2_m2: [0, 0, 0], angular_n_m_s_rad: [0, 0, 0]}
ground_contact: {points_m: [[0.1, 0.1, 0.1], [-0.1, 0.1, 0.1], [0.1, -0.1, 0.1], [-0.1, -0.1, 0.1]]}
)");
  const Csv csv = run({preset, "--seconds", "1", "--rate", "1000", "--altitude", "50", "--decimation", "10"});
  ASSERT_EQ(csv.rows.size(), 100u);
  // start: feet 50 m above the ground, body origin 0.1 m above the feet
  const double d0 = -50.1;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const double t = csv.at(i, "t_s");
    EXPECT_NEAR(csv.at(i, "d_m"), d0 + 0.5 * kG * t * t, 1e-6) << "t = " << t;
    EXPECT_NEAR(csv.at(i, "vd_m_s"), kG * t, 1e-6) << "t = " << t;
    EXPECT_EQ(csv.at(i, "on_ground"), 0.0);
  }
  // the accelerometer reads no specific force in free fall (noise only)
  EXPECT_NEAR(csv.at(99, "accel_z_m_s2"), 0.0, 0.3);
  EXPECT_NEAR(csv.at(99, "accel_x_m_s2"), 0.0, 0.3);
}

TEST(ModelRun, X500FallsSlightlySlowerThanVacuum) {
  // x500's body drag (0.1 N/(m/s)^2 along z) takes a little off 1/2 g t^2
  const Csv csv = run({"x500", "--seconds", "0.4", "--altitude", "10"});
  const double fall = csv.at(csv.rows.size() - 1, "d_m") - csv.at(0, "d_m");
  const double t0 = csv.at(0, "t_s"), t1 = csv.at(csv.rows.size() - 1, "t_s");
  const double vacuum = 0.5 * kG * (t1 * t1 - t0 * t0);
  EXPECT_LT(fall, vacuum);
  EXPECT_GT(fall, 0.97 * vacuum);
}

TEST(ModelRun, HoverThrottleHoldsLevelAfterSpinUp) {
  // x500 (models/presets/x500.yaml): m = 2.064 kg, k_F = 8.54858e-6, omega = 150 + 850 u,
  // 4 rotors up, coefficients at 1.225 kg/m^3; start 20 m above its 0.2 m resting height
  const double alt_msl = 488.0 + 20.2;
  const double sigma = isa_density(alt_msl) / 1.225;
  const double omega_h = std::sqrt(2.064 * kG / (4 * 8.54858e-6 * sigma));
  const double u = (omega_h - 150.0) / 850.0;
  ASSERT_GT(u, 0.7);
  ASSERT_LT(u, 0.76);

  // --throttle hover finds the same value
  ModelRunResult r;
  run({"x500", "--seconds", "0.004", "--throttle", "hover", "--altitude", "20"}, &r);
  EXPECT_NEAR(r.throttle_used, u, 1e-4);

  char u_text[32];
  std::snprintf(u_text, sizeof u_text, "%.12f", u);
  const Csv csv = run({"x500", "--seconds", "3", "--throttle", u_text, "--armed", "--altitude", "20"});
  ASSERT_EQ(csv.rows.size(), 750u);
  // while the rotors spin up from rest (first order, tau_up = 12.5 ms) the
  // thrust deficit integrates to g * 1.5 tau of sink rate; then the forces balance
  const double sink = kG * 1.5 * 0.0125;
  const std::size_t at_1s = 249, at_3s = 749;
  EXPECT_NEAR(csv.at(at_3s, "vd_m_s"), sink, 0.15 * sink);
  EXPECT_NEAR(csv.at(at_3s, "vd_m_s"), csv.at(at_1s, "vd_m_s"), 0.01);
  EXPECT_NEAR(csv.at(at_3s, "d_m"), -20.2 + sink * 3.0, 0.1);
  // level: no tilt, no turn, no drift
  for (const char* c : {"roll_deg", "pitch_deg", "yaw_deg", "n_m", "e_m", "p_rad_s", "q_rad_s", "r_rad_s"})
    EXPECT_NEAR(csv.at(at_3s, c), 0.0, 1e-6) << c;
  EXPECT_EQ(csv.at(at_3s, "on_ground"), 0.0);
  // the accelerometer reads 1 g up (specific force of the thrust)
  EXPECT_NEAR(csv.at(at_3s, "accel_z_m_s2"), -kG, 0.3);
}

TEST(ModelRun, CommandScheduleTakesEffectAtItsTime) {
  const Csv csv = run({"x500", "--seconds", "1.5", "--armed", "--commands", "0:0,0,0,0; 0.5:0.9,0.9,0.9,0.9"});
  ASSERT_EQ(csv.rows.size(), 375u);
  // row i is the state at (i + 1) / 250 s: idle rotors cannot lift it before 0.5 s
  EXPECT_EQ(csv.at(124, "on_ground"), 1.0);
  EXPECT_NEAR(csv.at(124, "vd_m_s"), 0.0, 1e-3);
  EXPECT_EQ(csv.at(374, "on_ground"), 0.0);
  EXPECT_LT(csv.at(374, "vd_m_s"), -1.0);  // climbing
}

TEST(ModelRun, WindPushesAHoveringVehicleDownwind) {
  const Csv csv = run({"x500", "--seconds", "2", "--throttle", "hover", "--armed", "--altitude", "20", "--wind",
                       "4,0,0", "--seed", "3"});
  EXPECT_GT(csv.at(499, "vn_m_s"), 0.2);
  EXPECT_NEAR(csv.at(499, "ve_m_s"), 0.0, 0.05);
}

TEST(ModelRun, SensorsFileSetsRatesAndIsChecked) {
  const std::string good = temp_file("sensors_good.yaml", "sensors:\n  gps: {rate_hz: 5}\n");
  const Csv csv = run({"x500", "--seconds", "1", "--sensors", good});
  double gps = 0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) gps += csv.at(i, "gps_updated");
  EXPECT_EQ(gps, 5);

  const std::string typo = temp_file("sensors_typo.yaml", "sensors:\n  gps: {rate_hzz: 5}\n");
  const std::string msg = error_of({"x500", "--sensors", typo});
  EXPECT_NE(msg.find("--sensors " + typo), std::string::npos) << msg;
  EXPECT_NE(msg.find("rate_hzz"), std::string::npos) << msg;
}

TEST(ModelRun, BadArgumentsAreRefusedByName) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "PRESET: missing"},
      {{"x500", "iris"}, "unexpected argument 'iris'"},
      {{"x500", "--bogus"}, "--bogus: unknown option"},
      {{"x500", "--seconds", "abc"}, "--seconds: expected a number > 0"},
      {{"x500", "--seconds", "-1"}, "--seconds: expected a number > 0"},
      {{"x500", "--rate"}, "--rate: missing value"},
      {{"x500", "--decimation", "0"}, "--decimation: expected a whole number from 1"},
      {{"x500", "--throttle", "1.5"}, "--throttle: expected a number >= 0 and <= 1"},
      {{"x500", "--throttle", "0.5", "--commands", "0:1,1,1,1"}, "--throttle and --commands"},
      {{"x500", "--commands", "0:0.5;0:0.6"}, "--commands entry 2 ('0:0.6'): times must increase"},
      {{"x500", "--commands", "0.5"}, "--commands entry 1 ('0.5'): expected TIME:U1,U2"},
      {{"x500", "--commands", "0:0.5,x"}, "--commands entry 1 ('0:0.5,x'): expected actuator values in [-1, 1]"},
      {{"x500", "--wind", "1,2"}, "--wind: expected three numbers N,E,D"},
      {{"x500", "--armed=1"}, "--armed: takes no value"},
      {{"x500", "--plot", "a.png"}, "--plot: needs --out"},
      {{"x500", "--seed", "-3"}, "--seed: expected a whole number"},
      {{"x500", "--seconds", "0.001"}, "--seconds 0.001: shorter than one step"},
      // found only when the run is set up
      {{"no_such_preset"}, "PRESET 'no_such_preset': "},
      {{"x500", "--rate", "300"}, "--rate 300: "},
      {{"x500", "--commands", "0:0.5,0.5"}, "--commands entry 1: expected 4 values for the actuators of 'x500', got 2"},
      {{"rover", "--throttle", "hover"}, "--throttle hover: 'rover' is not a built-in multirotor"},
  };
  for (const auto& [args, expected] : cases) {
    const std::string msg = error_of(args);
    EXPECT_EQ(msg.rfind(expected, 0), 0u) << "args ending '" << (args.empty() ? "" : args.back()) << "': got '" << msg
                                          << "', expected it to start with '" << expected << "'";
  }
}

TEST(ModelRun, ParsesEveryOption) {
  const ModelRunOptions o = parse_model_run_args(
      {"iris",    "--seconds=2.5", "--rate", "500",    "--decimation", "2",      "--commands", "0:0.1,0.2;1.5:0.3,0.4;",
       "--armed", "--altitude",    "3",      "--wind", "1,-2,0.5",     "--seed", "42",         "--sensors",
       "s.yaml",  "--out",         "o.csv",  "--plot", "o.png"});
  EXPECT_EQ(o.preset, "iris");
  EXPECT_EQ(o.seconds, 2.5);
  EXPECT_EQ(o.rate_hz, 500.0);
  EXPECT_EQ(o.decimation, 2);
  ASSERT_EQ(o.commands.size(), 2u);
  EXPECT_EQ(o.commands[1].t_s, 1.5);
  EXPECT_EQ(o.commands[1].controls, (std::vector<double>{0.3, 0.4}));
  EXPECT_TRUE(o.armed);
  EXPECT_EQ(o.altitude_m, 3.0);
  ASSERT_TRUE(o.wind_ned_m_s.has_value());
  EXPECT_EQ(*o.wind_ned_m_s, Vec3(1, -2, 0.5));
  EXPECT_EQ(o.seed.value_or(0), 42u);
  EXPECT_EQ(o.sensors_file, "s.yaml");
  EXPECT_EQ(o.out_path, "o.csv");
  EXPECT_EQ(o.plot_path, "o.png");
  EXPECT_FALSE(o.throttle.has_value());
  EXPECT_TRUE(parse_model_run_args({"--help"}).help);
}

}  // namespace
}  // namespace hilsim::sim
