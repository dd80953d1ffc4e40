#pragma once
// Open-loop runs of one vehicle preset, written as CSV: the library behind
// the `hilsim-model` command (apps/hilsim_model.cpp is only its main()).
//
//   hilsim-model PRESET [--seconds S] [--rate HZ] [--decimation N]
//                [--throttle U|hover | --commands "t0:u1,u2,..;t1:.."] [--armed]
//                [--altitude M] [--wind N,E,D] [--seed N] [--sensors FILE.yaml]
//                [--out FILE.csv] [--plot FILE.png]
//
// run_model() builds a Vehicle from the preset (and the optional sensors /
// environment YAML), steps it round(S * rate) times with the actuator
// commands held piecewise constant, and writes one CSV row every
// `decimation` steps (the t = 0 state is not a row): S * rate / decimation
// rows after the header. Columns (model_run_csv_columns()):
//   t_s; truth: position and velocity NED, q_ned_body (w, x, y, z), roll /
//   pitch / yaw (deg, Z-Y-X), body rates FRD, on_ground; the latest sensor
//   outputs: IMU accel / gyro FRD, mag FRD, baro pressure / temperature /
//   pressure altitude, GPS lat / lon / alt MSL / velocity NED / fix type;
//   and four flags that say whether the IMU, mag, baro and GPS produced an
//   output since the previous row.
//
// Commands: --throttle U sets every actuator channel to U in [0, 1]
// ("hover": the multirotor's analytic hover throttle at the start altitude's
// air density, hover_throttle()); --commands gives `t:u1,..,un` entries with
// increasing t in seconds, one value per actuator channel of the model, each
// held from its t until the next (all zeros before the first).
// --altitude M starts the vehicle level M metres above where it would rest
// on the ground (0: on the ground).
// The sensors YAML holds `sensors:` and/or `environment:` maps as in
// sensor_config.h (a file with neither is read as the sensors map itself);
// --seed and --wind override what it sets.
//
// Errors: ModelRunError, whose message starts with the argument at fault
// ("--seconds: expected a number > 0 and <= 1e+07, got 'abc'"); a problem in
// a YAML file keeps ConfigError's file:line:key text behind that prefix
// ("PRESET 'x500b': ...", "--sensors s.yaml: s.yaml:3:9: key 'gps.rate_hzz' ...").
// Thread safety: the functions are reentrant; run_model reads preset files.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "math/types.h"
#include "sim/multirotor.h"
#include "sim/vehicle_state.h"

namespace hilsim::sim {

// a bad command-line argument; what() names it
class ModelRunError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// one --commands entry: the actuator values held from t_s on
struct CommandPoint {
  double t_s = 0.0;
  std::vector<double> controls;
};

struct ModelRunOptions {
  std::string preset;  // preset name or path (see model_preset.h)
  double seconds = 10.0;
  double rate_hz = 250.0;  // simulation rate
  int decimation = 1;  // a CSV row every this many steps
  std::optional<double> throttle;  // every channel, [0, 1]
  bool hover_throttle = false;  // --throttle hover
  std::vector<CommandPoint> commands;  // --commands (exclusive with throttle)
  bool armed = false;
  double altitude_m = 0.0;  // start height above the resting height
  std::optional<Vec3> wind_ned_m_s;  // mean wind, overrides the YAML
  std::optional<std::uint64_t> seed;  // sensors and environment, overrides the YAML
  std::string sensors_file;  // empty: default sensors and environment
  std::string out_path;  // empty: standard output (used by the caller)
  std::string plot_path;  // a PNG drawn from out_path (used by the caller)
  bool help = false;
};

struct ModelRunResult {
  std::uint64_t steps = 0;
  std::size_t rows = 0;
  double throttle_used = 0.0;  // the --throttle value (or the hover throttle)
  KinematicSample final_truth;
};

// usage text for --help and errors
std::string model_run_usage();
// the arguments after the program name; throws ModelRunError naming the bad one
ModelRunOptions parse_model_run_args(const std::vector<std::string>& args);
// "t0:u1,u2;t1:..." -> entries; throws ModelRunError naming the entry
std::vector<CommandPoint> parse_command_schedule(const std::string& text);

// the CSV header, one name per column
const std::vector<std::string>& model_run_csv_columns();

// throttle u in [0, 1] at which the rotors' thrust equals the weight at air
// density `air_density_kg_m3` (all rotors equal, axes as given):
//   omega_h = sqrt(m g / (k_F sigma sum_i(-a_i.z))), u = (omega_h - omega_min) / (omega_max - omega_min)
// throws ModelRunError when the rotors cannot lift the vehicle
double hover_throttle(const MultirotorParams& params, double air_density_kg_m3, double gravity_m_s2 = kStandardGravity);

// the run itself: CSV header and rows to `csv`; throws ModelRunError before the first row
ModelRunResult run_model(const ModelRunOptions& options, std::ostream& csv);

}  // namespace hilsim::sim
