// Simulation Engine benchmark (Google Benchmark): the cost of one vehicle
// step and of its parts, and how many vehicles one core can step.
//
//   hilsim-bench-sim [--benchmark_filter=REGEX] [--benchmark_repetitions=N] ...
//
// Every vehicle is an x500 (models/presets/x500.yaml, RK4) with all sensors
// on at their default rates: IMU 250 Hz (every step at a 250 Hz sim rate),
// magnetometer, barometer, airspeed, rangefinder and optical flow 50 Hz,
// GPS 10 Hz; WMM2025 field, ISA atmosphere, a per-vehicle mean wind.
// "flying" vehicles are armed and held near a per-vehicle altitude by a
// small PD pilot (HoverPilot below) whose tilt and altitude setpoints change
// every 2 s, plus per-step motor noise, so no two vehicles or steps see the
// same commands. "resting" vehicles sit disarmed on the ground (contact
// forces active). BM_HoverPilot times the pilot alone, to subtract.
//
// Counters: core_frac_1000x250Hz is the fraction of one core that 1000
// such vehicles at 250 Hz would need (1000 * 250 * time per vehicle step,
// CPU time); on_ground is the fraction of steps a vehicle touched the
// ground (0 for the flying cases: the pilot kept them airborne); height_m
// the fleet's mean height at the end. Google Benchmark prints the inverted
// rate core_frac_1000x250Hz with an "s" suffix: it is a plain fraction.
// BM_Fleet also reports heap_bytes_per_vehicle (glibc mallinfo2), the
// memory a vehicle's step walks through.
// Figures go in docs/performance.md; scripts/bench.sh runs this.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/config.h"
#include "math/random.h"
#include "math/rotation.h"
#include "sim/model_preset.h"
#include "sim/model_run.h"
#include "sim/multirotor.h"
#include "sim/vehicle.h"

namespace {

using namespace hilsim;
using namespace hilsim::sim;

const MultirotorParams& x500_params() {
  static const MultirotorParams params =
      read_multirotor_params(ConfigNode::load_file(find_model_preset("x500", default_model_search_path())));
  return params;
}

// per-step motor noise, shared by all vehicles (each reads it at its own offset)
const std::array<double, 4096>& motor_noise() {
  static const std::array<double, 4096> table = [] {
    std::array<double, 4096> t{};
    Rng rng(99);
    for (double& x : t) x = 0.01 * rng.gaussian();
    return t;
  }();
  return table;
}

// A PD attitude / altitude hold for a PX4 quad-X (motor 1 front-right CCW,
// 2 rear-left CCW, 3 front-left CW, 4 rear-right CW), in throttle units,
// tuned for the x500 (attitude ~10 rad/s, altitude ~2 rad/s). Setpoints:
// roll / pitch within +-4 deg and height 5..20 m, redrawn every 2 s.
class HoverPilot {
 public:
  HoverPilot(std::uint64_t seed, double sim_rate_hz)
      : rng_(seed),
        hold_steps_(static_cast<std::uint64_t>(2.0 * sim_rate_hz)),
        noise_offset_(static_cast<std::size_t>(seed * 977u)) {
    hover_u_ = hover_throttle(x500_params(), 1.17);
    redraw();
  }

  void command(const KinematicSample& kin, std::uint64_t step, ActuatorInput& u) {
    if (++since_redraw_ >= hold_steps_) redraw();
    const RigidBodyState& x = kin.state;
    // attitude error as a rotation vector (small angles), body frame
    Quat q_err = q_sp_.conjugate() * x.q_ned_body;
    if (q_err.w() < 0) q_err.coeffs() = -q_err.coeffs();
    const Vec3 e = 2.0 * q_err.vec();
    const double roll = -0.28 * e.x() - 0.039 * x.omega_body_rad_s.x();
    const double pitch = -0.28 * e.y() - 0.039 * x.omega_body_rad_s.y();
    const double yaw = -0.3 * e.z() - 0.1 * x.omega_body_rad_s.z();
    const double thrust = hover_u_ + 0.18 * (x.p_ned_m.z() - d_sp_m_) + 0.13 * x.v_ned_m_s.z();
    // mixer, plus noise
    const auto& noise = motor_noise();
    const std::size_t n = (noise_offset_ + 4 * step) & (noise.size() - 1);
    const double m[4] = {thrust - roll + pitch + yaw, thrust + roll - pitch + yaw, thrust + roll + pitch - yaw,
                         thrust - roll - pitch - yaw};
    for (std::size_t i = 0; i < 4; ++i)
      u.controls[i] = std::clamp(m[i] + noise[(n + i) & (noise.size() - 1)], 0.0, 1.0);
    u.armed = true;
  }

 private:
  void redraw() {
    since_redraw_ = 0;
    d_sp_m_ = -rng_.uniform(5.0, 20.0);
    EulerAngles sp;
    sp.roll_rad = rng_.uniform(-4.0, 4.0) * kDegToRad;
    sp.pitch_rad = rng_.uniform(-4.0, 4.0) * kDegToRad;
    q_sp_ = quat_from_euler(sp);
  }

  Rng rng_;
  std::uint64_t hold_steps_;
  std::uint64_t since_redraw_ = 0;
  std::size_t noise_offset_;
  double hover_u_ = 0.0;
  double d_sp_m_ = -10.0;
  Quat q_sp_ = Quat::Identity();
};

SensorSuiteConfig all_sensors(std::uint64_t seed) {
  SensorSuiteConfig c;
  c.seed = seed;
  c.airspeed.enabled = true;
  c.rangefinder.enabled = true;
  c.optical_flow.enabled = true;
  return c;
}

std::unique_ptr<Vehicle> make_vehicle(std::uint64_t seed, double sim_rate_hz, bool flying, bool turbulence = false) {
  VehicleSetup s;
  s.name = "x500-" + std::to_string(seed);
  s.sim_rate_hz = sim_rate_hz;
  s.sensors = all_sensors(seed);
  s.environment.seed = seed;
  // 0..5 m/s of mean wind from a direction of its own
  Rng rng(Rng::derive_seed(seed, 1000));
  const double dir = 2.0 * kPi * rng.uniform(), speed = 5.0 * rng.uniform();
  s.environment.wind.mean_ned_m_s = Vec3(speed * std::cos(dir), speed * std::sin(dir), 0.0);
  s.environment.wind.turbulence.enabled = turbulence;
  s.environment.wind.gust.enabled = turbulence;
  if (flying) {
    s.start_on_ground = false;
    s.initial.p_ned_m = Vec3(0.0, 0.0, -10.0);
  }
  return std::make_unique<Vehicle>(std::make_unique<Multirotor>(x500_params()), s);
}

// vehicles and their pilots, stepped round-robin
struct Fleet {
  std::vector<std::unique_ptr<Vehicle>> vehicles;
  std::vector<HoverPilot> pilots;
  std::vector<ActuatorInput> inputs;
  bool flying = true;
  std::uint64_t step = 0;
  std::uint64_t ground_steps = 0, steps = 0;

  Fleet(int n, double sim_rate_hz, bool fly, bool turbulence = false) : flying(fly) {
    for (int i = 0; i < n; ++i) {
      const auto seed = static_cast<std::uint64_t>(i + 1);
      vehicles.push_back(make_vehicle(seed, sim_rate_hz, fly, turbulence));
      pilots.emplace_back(seed, sim_rate_hz);
      inputs.emplace_back();
    }
  }

  void step_all() {
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      Vehicle& v = *vehicles[i];
      if (flying) pilots[i].command(v.truth(), step, inputs[i]);
      v.step(inputs[i]);
      ground_steps += v.truth().on_ground ? 1u : 0u;
    }
    steps += vehicles.size();
    ++step;
  }

  // let the rotors spin up and the pilots settle before timing
  void warm_up(double seconds) {
    const auto n = static_cast<std::uint64_t>(seconds * vehicles.front()->sim_rate_hz());
    for (std::uint64_t k = 0; k < n; ++k) step_all();
    ground_steps = steps = 0;
  }
};

void report(benchmark::State& state, const Fleet& fleet, std::int64_t vehicle_steps) {
  state.SetItemsProcessed(vehicle_steps);
  // 1000 * 250 * (cpu time / vehicle steps)
  state.counters["core_frac_1000x250Hz"] = benchmark::Counter(
      static_cast<double>(vehicle_steps) / 250000.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["on_ground"] =
      fleet.steps ? static_cast<double>(fleet.ground_steps) / static_cast<double>(fleet.steps) : 0.0;
  // mean height above the ground at the end (the pilots hold 5..20 m)
  double height_m = 0.0;
  for (const auto& v : fleet.vehicles) height_m -= v->truth().state.p_ned_m.z();
  state.counters["height_m"] = height_m / static_cast<double>(fleet.vehicles.size());
  const SensorOutputs& s = fleet.vehicles.front()->sensors();
  benchmark::DoNotOptimize(s.imu.accel_frd_m_s2.x());
}

// one vehicle with all its sensors: args (sim rate Hz, flying)
void BM_VehicleStep(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(0));
  Fleet fleet(1, rate, state.range(1) != 0);
  fleet.warm_up(2.0);
  for (auto _ : state) fleet.step_all();
  report(state, fleet, state.iterations());
}
BENCHMARK(BM_VehicleStep)
    ->ArgNames({"rate_hz", "flying"})
    ->Args({250, 1})
    ->Args({250, 0})
    ->Args({1000, 1})
    ->Args({1000, 0});

// the same with Dryden turbulence and gusts on
void BM_VehicleStepTurbulence(benchmark::State& state) {
  Fleet fleet(1, 250.0, true, true);
  fleet.warm_up(2.0);
  for (auto _ : state) fleet.step_all();
  report(state, fleet, state.iterations());
}
BENCHMARK(BM_VehicleStepTurbulence);

// N vehicles round-robin on one core, 250 Hz, flying
void BM_Fleet(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::size_t heap_before = mallinfo2().uordblks;
  Fleet fleet(n, 250.0, true);
  const std::size_t heap_after = mallinfo2().uordblks;
  fleet.warm_up(1.0);
  for (auto _ : state) fleet.step_all();
  report(state, fleet, state.iterations() * n);
  // heap held per vehicle (model, environment, sensors with their delay lines, pilot)
  state.counters["heap_bytes_per_vehicle"] = static_cast<double>(heap_after - heap_before) / static_cast<double>(n);
}
BENCHMARK(BM_Fleet)->ArgName("vehicles")->Arg(1)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

// the DynamicsModel step alone (x500 multirotor, RK4, ground contact), flying
// with the pilot (subtract BM_HoverPilot) or resting; the environment sample
// is the one the vehicle would see
void BM_DynamicsStep(benchmark::State& state) {
  const bool flying = state.range(0) != 0;
  const double dt = 1.0 / 250.0;
  std::unique_ptr<DynamicsModel> model = std::make_unique<Multirotor>(x500_params());
  RigidBodyState x0;
  x0.p_ned_m = Vec3(0, 0, flying ? -10.0 : -model->ground_clearance_m());
  model->reset(x0);
  Environment env(EnvironmentConfig{});
  EnvironmentSample e = env.sample(x0.p_ned_m, 0);
  e.wind_ned_m_s = Vec3(2.0, 1.0, 0.0);
  HoverPilot pilot(7, 250.0);
  ActuatorInput u;
  std::uint64_t k = 0, ground = 0;
  for (; k < 500; ++k) {
    if (flying) pilot.command(model->sample(), k, u);
    model->step(u, e, {}, dt);
  }
  for (auto _ : state) {
    if (flying) pilot.command(model->sample(), k, u);
    model->step(u, e, {}, dt);
    ground += model->sample().on_ground ? 1u : 0u;
    ++k;
  }
  state.counters["on_ground"] = static_cast<double>(ground) / static_cast<double>(state.iterations());
  benchmark::DoNotOptimize(model->sample().state.p_ned_m.z());
}
BENCHMARK(BM_DynamicsStep)->ArgName("flying")->Arg(1)->Arg(0);

// the pilot alone, on a recorded flight
void BM_HoverPilot(benchmark::State& state) {
  Fleet fleet(1, 250.0, true);
  std::vector<KinematicSample> flight;
  for (int k = 0; k < 2048; ++k) {
    fleet.step_all();
    flight.push_back(fleet.vehicles.front()->truth());
  }
  HoverPilot pilot(3, 250.0);
  ActuatorInput u;
  std::uint64_t k = 0;
  for (auto _ : state) {
    pilot.command(flight[k & 2047], k, u);
    benchmark::DoNotOptimize(u.controls.data());
    ++k;
  }
}
BENCHMARK(BM_HoverPilot);

// the SensorSuite update alone (all seven sensors) at a sim rate, fed a
// recorded 8 s flight of truth and environment samples
void BM_SensorSuiteUpdate(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(0));
  Fleet fleet(1, rate, true);
  const std::size_t n = 2048;
  std::vector<KinematicSample> kin;
  std::vector<EnvironmentSample> env_samples;
  for (std::size_t k = 0; k < n; ++k) {
    fleet.step_all();
    kin.push_back(fleet.vehicles.front()->truth());
    env_samples.push_back(fleet.vehicles.front()->environment_sample());
  }
  EnvironmentConfig ec;
  Environment env(ec);
  SensorSuiteConfig sc = all_sensors(5);
  sc.sim_rate_hz = rate;
  SensorSuite suite(sc);
  const TimeNs period = period_ns(rate);
  std::uint64_t k = 0;
  for (auto _ : state) {
    ++k;
    suite.update(k, static_cast<TimeNs>(k) * period, kin[k & (n - 1)], env, env_samples[k & (n - 1)]);
    benchmark::DoNotOptimize(suite.outputs().updated);
  }
}
BENCHMARK(BM_SensorSuiteUpdate)->ArgName("rate_hz")->Arg(250)->Arg(1000);

}  // namespace

BENCHMARK_MAIN();
