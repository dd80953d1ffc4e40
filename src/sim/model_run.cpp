#include "sim/model_run.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <sstream>

#include "common/config.h"
#include "math/rotation.h"
#include "sim/model_preset.h"
#include "sim/sensor_config.h"
#include "sim/vehicle.h"

namespace hilsim::sim {
namespace {

[[noreturn]] void bad(const std::string& what) { throw ModelRunError(what); }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// a whole-string finite number, or nothing
std::optional<double> to_double(const std::string& text) {
  const std::string s = trim(text);
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

double number_arg(const std::string& name, const std::string& text, double min, double max, bool min_open) {
  const auto v = to_double(text);
  const char* lo = min_open ? "> " : ">= ";
  std::ostringstream range;
  range << lo << min << " and <= " << max;
  if (!v) bad(name + ": expected a number " + range.str() + ", got '" + text + "'");
  if ((min_open ? !(*v > min) : !(*v >= min)) || !(*v <= max))
    bad(name + ": expected a number " + range.str() + ", got " + text);
  return *v;
}

long long integer_arg(const std::string& name, const std::string& text, long long min, long long max) {
  const std::string s = trim(text);
  char* end = nullptr;
  errno = 0;
  const long long v = s.empty() ? 0 : std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || v < min || v > max)
    bad(name + ": expected a whole number from " + std::to_string(min) + " to " + std::to_string(max) + ", got '" +
        text + "'");
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto pos = s.find(sep, start);
    parts.push_back(s.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  return parts;
}

Vec3 vec3_arg(const std::string& name, const std::string& text) {
  const auto parts = split(text, ',');
  if (parts.size() != 3) bad(name + ": expected three numbers N,E,D, got '" + text + "'");
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const auto x = to_double(parts[static_cast<std::size_t>(i)]);
    if (!x) bad(name + ": expected three numbers N,E,D, got '" + text + "'");
    v[i] = *x;
  }
  if (v.norm() > 100.0) bad(name + ": wind faster than 100 m/s ('" + text + "')");
  return v;
}

// "--key=value" or "--key value"
class ArgCursor {
 public:
  explicit ArgCursor(const std::vector<std::string>& all) : args(all) {}

  const std::vector<std::string>& args;
  std::size_t i = 0;
  std::string inline_value;
  bool has_inline = false;

  std::string value(const std::string& key) {
    if (has_inline) return inline_value;
    if (i + 1 >= args.size()) bad(key + ": missing value");
    return args[++i];
  }
};

void format_field(std::string& line, const char* fmt, double v) {
  char buf[48];
  const int n = std::snprintf(buf, sizeof buf, fmt, v);
  if (!line.empty()) line.push_back(',');
  line.append(buf, static_cast<std::size_t>(n));
}

void format_vec(std::string& line, const Vec3& v) {
  for (int i = 0; i < 3; ++i) format_field(line, "%.9g", v[i]);
}

void format_flag(std::string& line, bool b) {
  line.push_back(',');
  line.push_back(b ? '1' : '0');
}

// the sensors file: `sensors:` / `environment:` maps, or the sensors map itself
void read_sensors_file(const std::string& path, double rate_hz, SensorSuiteConfig& sensors,
                       EnvironmentConfig& environment) {
  const ConfigNode root = ConfigNode::load_file(path);
  if (root.defined() && !root.is_map()) root.fail("expected a map with 'sensors' and/or 'environment'");
  if (root.has("sensors") || root.has("environment")) {
    root.expect_keys({"sensors", "environment"});
    sensors = read_sensor_suite_config(root["sensors"], rate_hz);
    environment = read_environment_config(root["environment"]);
  } else {
    sensors = read_sensor_suite_config(root, rate_hz);
  }
}

std::string rate_text(double rate_hz) {
  std::ostringstream s;
  s << rate_hz;
  return s.str();
}

}  // namespace

std::string model_run_usage() {
  return "usage: hilsim-model PRESET [options]\n"
         "  simulate a vehicle preset open-loop and write a CSV of its state and sensor outputs\n"
         "  PRESET                 preset name (x500, iris, hexa, rover) or path to a preset YAML\n"
         "  --seconds S            simulated time (default 10)\n"
         "  --rate HZ              simulation rate (default 250; sensor rates must divide it)\n"
         "  --decimation N         write every N-th step (default 1)\n"
         "  --throttle U|hover     every actuator channel at U in [0, 1], or the analytic hover throttle\n"
         "  --commands SCHEDULE    \"t0:u1,u2,u3,u4;t1:...\": values held from each t (s) on\n"
         "  --armed                arm the vehicle (a multirotor's rotors spin only when armed)\n"
         "  --altitude M           start M metres above the resting height (default 0: on the ground)\n"
         "  --wind N,E,D           mean wind in NED, m/s\n"
         "  --seed N               random seed of the sensors and the environment\n"
         "  --sensors FILE.yaml    sensor / environment settings (see src/sim/sensor_config.h)\n"
         "  --out FILE.csv         output file (default: standard output)\n"
         "  --plot FILE.png        also draw altitude, track and attitude (needs --out)\n";
}

std::vector<CommandPoint> parse_command_schedule(const std::string& text) {
  std::vector<CommandPoint> points;
  const auto entries = split(text, ';');
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const std::string entry = trim(entries[e]);
    if (entry.empty() && e + 1 == entries.size() && e > 0) break;  // a trailing ';'
    const std::string where = "--commands entry " + std::to_string(e + 1) + " ('" + entry + "')";
    const auto colon = entry.find(':');
    if (colon == std::string::npos) bad(where + ": expected TIME:U1,U2,...");
    CommandPoint p;
    const auto t = to_double(entry.substr(0, colon));
    if (!t || *t < 0.0) bad(where + ": the time must be a number >= 0 (seconds)");
    p.t_s = *t;
    if (!points.empty() && !(p.t_s > points.back().t_s))
      bad(where + ": times must increase (the previous entry is at " + rate_text(points.back().t_s) + " s)");
    for (const std::string& u : split(entry.substr(colon + 1), ',')) {
      const auto v = to_double(u);
      if (!v || *v < -1.0 || *v > 1.0) bad(where + ": expected actuator values in [-1, 1], got '" + trim(u) + "'");
      p.controls.push_back(*v);
    }
    if (p.controls.size() > static_cast<std::size_t>(ActuatorInput::kMaxChannels))
      bad(where + ": more than " + std::to_string(ActuatorInput::kMaxChannels) + " actuator values");
    points.push_back(std::move(p));
  }
  if (points.empty()) bad("--commands: empty schedule");
  return points;
}

ModelRunOptions parse_model_run_args(const std::vector<std::string>& args) {
  ModelRunOptions o;
  bool have_throttle = false, have_commands = false;
  ArgCursor c(args);
  for (; c.i < args.size(); ++c.i) {
    std::string a = args[c.i];
    c.has_inline = false;
    if (a.rfind("--", 0) == 0) {
      if (const auto eq = a.find('='); eq != std::string::npos) {
        c.inline_value = a.substr(eq + 1);
        c.has_inline = true;
        a = a.substr(0, eq);
      }
    }
    auto no_value = [&] {
      if (c.has_inline) bad(a + ": takes no value");
    };
    if (a == "-h" || a == "--help") {
      o.help = true;
    } else if (a == "--seconds") {
      o.seconds = number_arg(a, c.value(a), 0.0, 1e7, true);
    } else if (a == "--rate") {
      o.rate_hz = number_arg(a, c.value(a), 0.0, 1e6, true);
    } else if (a == "--decimation") {
      o.decimation = static_cast<int>(integer_arg(a, c.value(a), 1, 1000000000));
    } else if (a == "--throttle") {
      const std::string v = c.value(a);
      if (trim(v) == "hover") {
        o.hover_throttle = true;
      } else {
        o.throttle = number_arg(a, v, 0.0, 1.0, false);
      }
      have_throttle = true;
    } else if (a == "--commands") {
      o.commands = parse_command_schedule(c.value(a));
      have_commands = true;
    } else if (a == "--armed") {
      no_value();
      o.armed = true;
    } else if (a == "--altitude") {
      o.altitude_m = number_arg(a, c.value(a), 0.0, 1e5, false);
    } else if (a == "--wind") {
      o.wind_ned_m_s = vec3_arg(a, c.value(a));
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(integer_arg(a, c.value(a), 0, 9223372036854775807LL));
    } else if (a == "--sensors") {
      o.sensors_file = c.value(a);
      if (o.sensors_file.empty()) bad("--sensors: empty file name");
    } else if (a == "--out") {
      o.out_path = c.value(a);
      if (o.out_path.empty()) bad("--out: empty file name");
    } else if (a == "--plot") {
      o.plot_path = c.value(a);
      if (o.plot_path.empty()) bad("--plot: empty file name");
    } else if (a.size() > 1 && a[0] == '-') {
      bad(a + ": unknown option (see --help)");
    } else if (o.preset.empty()) {
      o.preset = a;
    } else {
      bad("unexpected argument '" + a + "' (the preset is already '" + o.preset + "')");
    }
  }
  if (o.help) return o;
  if (o.preset.empty()) bad("PRESET: missing (a preset name such as x500, or a preset file)");
  if (have_throttle && have_commands) bad("--throttle and --commands: give one or the other");
  if (!o.plot_path.empty() && o.out_path.empty()) bad("--plot: needs --out FILE.csv (the figure is drawn from it)");
  const double steps = std::round(o.seconds * o.rate_hz);
  if (steps < 1.0)
    bad("--seconds " + rate_text(o.seconds) + ": shorter than one step at --rate " + rate_text(o.rate_hz));
  if (steps > 1e10)
    bad("--seconds " + rate_text(o.seconds) + ": more than 1e10 steps at --rate " + rate_text(o.rate_hz));
  return o;
}

const std::vector<std::string>& model_run_csv_columns() {
  static const std::vector<std::string> columns = {"t_s",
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
  return columns;
}

double hover_throttle(const MultirotorParams& params, double air_density_kg_m3, double gravity_m_s2) {
  // vertical thrust per k_F omega^2, summed over the rotors
  double lift_per_kf = 0.0;
  for (const RotorParams& r : params.rotors) lift_per_kf += -r.axis_body.normalized().z();
  const double sigma = air_density_kg_m3 / params.reference_density_kg_m3;
  if (!(lift_per_kf > 0.0) || !(sigma > 0.0)) bad("--throttle hover: the rotors of '" + params.name + "' give no lift");
  const double omega_h =
      std::sqrt(params.body.mass_kg * gravity_m_s2 / (params.motor.thrust_coefficient_n_s2 * sigma * lift_per_kf));
  const MotorParams& m = params.motor;
  const double u = (omega_h - m.omega_min_rad_s) / (m.omega_max_rad_s - m.omega_min_rad_s);
  if (u > 1.0)
    bad("--throttle hover: '" + params.name + "' cannot hover (needs " + rate_text(omega_h) + " rad/s, max " +
        rate_text(m.omega_max_rad_s) + ")");
  return u < 0.0 ? 0.0 : u;
}

ModelRunResult run_model(const ModelRunOptions& options, std::ostream& csv) {
  // the model
  std::unique_ptr<DynamicsModel> model;
  try {
    model = load_model(options.preset);
  } catch (const std::exception& e) {  // ConfigError, or a model's own invalid_argument / load failure
    bad("PRESET '" + options.preset + "': " + e.what());
  }

  // sensors and environment
  VehicleSetup setup;
  setup.name = std::string(model->name());
  setup.sim_rate_hz = options.rate_hz;
  if (!options.sensors_file.empty()) {
    try {
      read_sensors_file(options.sensors_file, options.rate_hz, setup.sensors, setup.environment);
    } catch (const ConfigError& e) {
      bad("--sensors " + options.sensors_file + ": " + e.what());
    }
  }
  if (options.seed) {
    setup.sensors.seed = *options.seed;
    setup.environment.seed = *options.seed;
  }
  if (options.wind_ned_m_s) setup.environment.wind.mean_ned_m_s = *options.wind_ned_m_s;
  if (options.altitude_m > 0.0) {
    // level, `altitude_m` above the resting height over the flat ground at z = 0
    setup.start_on_ground = false;
    setup.initial.p_ned_m = Vec3(0.0, 0.0, -model->ground_clearance_m() - options.altitude_m);
  }
  const int channels = model->actuator_count();
  std::unique_ptr<Vehicle> vehicle;
  try {
    vehicle = std::make_unique<Vehicle>(std::move(model), setup);
  } catch (const std::invalid_argument& e) {
    bad("--rate " + rate_text(options.rate_hz) + ": " + e.what());
  }

  // the command schedule: one entry for --throttle, none for "all zeros"
  ModelRunResult result;
  std::vector<CommandPoint> schedule = options.commands;
  for (std::size_t i = 0; i < schedule.size(); ++i)
    if (schedule[i].controls.size() != static_cast<std::size_t>(channels))
      bad("--commands entry " + std::to_string(i + 1) + ": expected " + std::to_string(channels) +
          " values for the actuators of '" + setup.name + "', got " + std::to_string(schedule[i].controls.size()));
  if (options.hover_throttle || options.throttle) {
    double u = options.throttle.value_or(0.0);
    if (options.hover_throttle) {
      const auto* mr = dynamic_cast<const Multirotor*>(&vehicle->model());
      if (!mr) bad("--throttle hover: '" + setup.name + "' is not a built-in multirotor");
      const Vec3 p0 = vehicle->truth().state.p_ned_m;
      u = hover_throttle(mr->params(), vehicle->environment().atmosphere(p0).density_kg_m3,
                         vehicle->environment().gravity_ned_m_s2(p0).norm());
    }
    schedule = {CommandPoint{0.0, std::vector<double>(static_cast<std::size_t>(channels), u)}};
    result.throttle_used = u;
  }

  // header
  std::string line;
  for (const std::string& name : model_run_csv_columns()) {
    if (!line.empty()) line.push_back(',');
    line += name;
  }
  line.push_back('\n');
  csv << line;

  // run: the command in force at the start of a step is held over it
  const auto steps = static_cast<std::uint64_t>(std::llround(options.seconds * options.rate_hz));
  const auto decimation = static_cast<std::uint64_t>(options.decimation);
  ActuatorInput input;
  input.armed = options.armed;
  std::size_t next = 0;
  bool imu = false, mag = false, baro = false, gps = false;
  line.reserve(1024);
  for (std::uint64_t k = 1; k <= steps; ++k) {
    const double t_s = ns_to_s(vehicle->time_ns());
    while (next < schedule.size() && schedule[next].t_s <= t_s + 1e-9) {
      for (std::size_t c = 0; c < schedule[next].controls.size(); ++c) input.controls[c] = schedule[next].controls[c];
      ++next;
    }
    vehicle->step(input);
    const SensorOutputs& s = vehicle->sensors();
    imu = imu || s.imu_updated();
    mag = mag || s.mag_updated();
    baro = baro || s.baro_updated();
    gps = gps || s.gps_updated;
    if (k % decimation != 0) continue;

    // one row
    const KinematicSample& kin = vehicle->truth();
    const RigidBodyState& x = kin.state;
    const EulerAngles e = euler_from_quat(x.q_ned_body);
    line.clear();
    format_field(line, "%.9g", ns_to_s(vehicle->time_ns()));
    format_vec(line, x.p_ned_m);
    format_vec(line, x.v_ned_m_s);
    format_field(line, "%.9g", x.q_ned_body.w());
    format_field(line, "%.9g", x.q_ned_body.x());
    format_field(line, "%.9g", x.q_ned_body.y());
    format_field(line, "%.9g", x.q_ned_body.z());
    format_field(line, "%.9g", e.roll_rad * kRadToDeg);
    format_field(line, "%.9g", e.pitch_rad * kRadToDeg);
    format_field(line, "%.9g", e.yaw_rad * kRadToDeg);
    format_vec(line, x.omega_body_rad_s);
    format_flag(line, kin.on_ground);
    format_vec(line, s.imu.accel_frd_m_s2);
    format_vec(line, s.imu.gyro_frd_rad_s);
    format_vec(line, s.mag.field_frd_gauss);
    format_field(line, "%.9g", s.baro.pressure_hpa);
    format_field(line, "%.9g", s.baro.temperature_c);
    format_field(line, "%.9g", s.baro.pressure_altitude_m);
    format_field(line, "%.10f", s.gps.lat_deg);
    format_field(line, "%.10f", s.gps.lon_deg);
    format_field(line, "%.9g", s.gps.alt_msl_m);
    format_vec(line, s.gps.v_ned_m_s);
    format_field(line, "%.0f", static_cast<double>(s.gps.fix_type));
    format_flag(line, imu);
    format_flag(line, mag);
    format_flag(line, baro);
    format_flag(line, gps);
    line.push_back('\n');
    csv << line;
    imu = mag = baro = gps = false;
    ++result.rows;
  }
  result.steps = steps;
  result.final_truth = vehicle->truth();
  return result;
}

}  // namespace hilsim::sim
