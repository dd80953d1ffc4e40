#pragma once
// Test helper: one simulated vehicle (sim::Vehicle from a model preset, with
// sensor noise, wind and turbulence) flown in process by a FlightController
// at the simulation rate. The controller sees only the simulated sensors;
// tests judge it by the vehicle's truth.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "autopilot/flight_controller.h"
#include "common/time.h"
#include "common/config.h"
#include "sim/model_preset.h"
#include "sim/multirotor.h"
#include "sim/vehicle.h"

namespace hilsim::autopilot::testing {

// the simulated receiver's output as the flight controller's GPS input
inline GpsInput gps_input(const sim::GpsSample& gps, std::uint64_t t_us) {
  GpsInput g;
  g.t_us = t_us;
  g.lat_deg = gps.lat_deg;
  g.lon_deg = gps.lon_deg;
  g.alt_msl_m = gps.alt_msl_m;
  g.v_ned_m_s = gps.v_ned_m_s;
  g.fix_type = gps.fix_type;
  g.eph_m = gps.eph_m;
  g.epv_m = gps.epv_m;
  g.satellites = gps.satellites_visible;
  return g;
}

// How the simulated vehicle differs from what the autopilot's airframe file
// says (a real vehicle never matches its configuration exactly).
struct ModelMismatch {
  double mass_scale = 1.0;
  Vec3 inertia_scale = Vec3::Ones();
  double thrust_coefficient_scale = 1.0;
  double motor_time_constant_scale = 1.0;
};

struct FlightHarnessOptions {
  std::string model = "x500";  // the simulated preset (models/presets)
  std::string airframe;  // the autopilot's airframe (airframes/); empty: same name as model
  ModelMismatch mismatch;
  double sim_rate_hz = 250.0;
  std::uint64_t seed = 7;
  Vec3 wind_mean_ned_m_s = Vec3::Zero();
  bool turbulence = false;
  double turbulence_wind_speed_20ft_m_s = -1.0;  // negative: the mean wind's speed
  bool rangefinder = false;
  bool gps = true;
  int gps_fix_type = 3;
  // the receiver's slowly wandering position error (Gauss-Markov, 0.2 m / 0.3 m, 60 s); its white noise stays on
  bool gps_wander = true;
};

// an event with the truth at the moment it was taken
struct RecordedEvent {
  Event event;
  Vec3 truth_p_ned_m;
  Vec3 gps_error_ned_m;
  double t_s;
};

class FlightHarness {
 public:
  explicit FlightHarness(const FlightHarnessOptions& options = {}) : options_(options) {
    sim::VehicleSetup setup;
    setup.sim_rate_hz = options.sim_rate_hz;
    setup.environment.seed = Rng::derive_seed(options.seed, 100);
    setup.environment.wind.mean_ned_m_s = options.wind_mean_ned_m_s;
    setup.environment.wind.turbulence.enabled = options.turbulence;
    setup.environment.wind.turbulence.wind_speed_20ft_m_s = options.turbulence_wind_speed_20ft_m_s;
    setup.sensors.seed = options.seed;
    setup.sensors.rangefinder.enabled = options.rangefinder;
    setup.sensors.gps.enabled = options.gps;
    setup.sensors.gps.fix_type = options.gps_fix_type;
    if (!options.gps_wander) {
      setup.sensors.gps.horizontal_gm_stddev_m = 0.0;
      setup.sensors.gps.vertical_gm_stddev_m = 0.0;
    }
    const std::string preset = std::string(HILSIM_SOURCE_DIR) + "/models/presets/" + options.model + ".yaml";
    sim::MultirotorParams params = sim::read_multirotor_params(ConfigNode::load_file(preset));
    const ModelMismatch& m = options.mismatch;
    params.body.mass_kg *= m.mass_scale;
    params.body.inertia_body_kg_m2 = m.inertia_scale.asDiagonal() * params.body.inertia_body_kg_m2;
    params.motor.thrust_coefficient_n_s2 *= m.thrust_coefficient_scale;
    params.motor.time_constant_up_s *= m.motor_time_constant_scale;
    params.motor.time_constant_down_s *= m.motor_time_constant_scale;
    vehicle_ = std::make_unique<sim::Vehicle>(std::make_unique<sim::Multirotor>(params), setup);
    FlightControllerConfig config;
    config.airframe = load_airframe(options.airframe.empty() ? options.model : options.airframe,
                                    {std::string(HILSIM_SOURCE_DIR) + "/airframes"});
    fc_ = std::make_unique<FlightController>(config);
  }

  sim::Vehicle& vehicle() { return *vehicle_; }
  FlightController& fc() { return *fc_; }
  const Status& status() const { return fc_->status(); }
  double t_s() const { return ns_to_s(vehicle_->time_ns()); }
  std::uint64_t t_us() const { return ns_to_us(vehicle_->time_ns()); }
  const Vec3& truth_p() const { return vehicle_->truth().state.p_ned_m; }
  const Vec3& truth_v() const { return vehicle_->truth().state.v_ned_m_s; }
  // the GPS receiver's slowly wandering error: what no estimator can see
  Vec3 gps_error() const {
    const sim::Gps* gps = vehicle_->sensor_suite().gps();
    return gps ? gps->position_error_ned_m() : Vec3::Zero();
  }
  const std::vector<RecordedEvent>& events() const { return events_; }
  // called after every step (e.g. to send landing targets)
  void set_hook(std::function<void(FlightHarness&)> hook) { hook_ = std::move(hook); }

  void step() {
    sim::ActuatorInput input;
    input.armed = fc_->status().armed;
    for (int i = 0; i < sim::ActuatorInput::kMaxChannels; ++i) input.controls[i] = outputs_[i];
    vehicle_->step(input);
    const sim::SensorOutputs& s = vehicle_->sensors();
    const std::uint64_t t = ns_to_us(s.t_ns);
    if (s.mag_updated()) fc_->on_mag({t, s.mag.field_frd_gauss});
    if (s.baro_updated()) fc_->on_baro({t, s.baro.pressure_hpa, s.baro.temperature_c, s.baro.pressure_altitude_m});
    if (s.gps_updated && feed_gps) fc_->on_gps(gps_input(s.gps, t));
    if (s.range_updated) fc_->on_range({t, s.range.distance_m, s.range.valid});
    if (s.imu_updated()) {
      fc_->on_imu({t, s.imu.accel_frd_m_s2, s.imu.gyro_frd_rad_s + gyro_fault_rad_s});
      outputs_ = fc_->update(t);
    }
    for (Event& e : fc_->take_events()) events_.push_back({std::move(e), truth_p(), gps_error(), t_s()});
    if (hook_) hook_(*this);
  }

  void run_for(double seconds) {
    const double end = t_s() + seconds;
    while (t_s() < end - 1e-9) step();
  }
  // steps until `done` holds or `timeout_s` passes; true when it held
  bool run_until(const std::function<bool()>& done, double timeout_s) {
    const double end = t_s() + timeout_s;
    while (t_s() < end) {
      step();
      if (done()) return true;
    }
    return false;
  }
  // tries to arm every 0.1 s
  bool arm_when_ready(double timeout_s) {
    const double end = t_s() + timeout_s;
    while (t_s() < end) {
      if (fc_->arm().accepted()) return true;
      run_for(0.1);
    }
    return false;
  }
  // faults at the autopilot's inputs, settable at any time: a gyro bias step
  // (added to every gyro sample) and a GPS outage (no GPS samples reach it)
  Vec3 gyro_fault_rad_s = Vec3::Zero();
  bool feed_gps = true;

  int count_events(Event::Kind kind) const {
    int n = 0;
    for (const RecordedEvent& e : events_) n += e.event.kind == kind;
    return n;
  }

 private:
  FlightHarnessOptions options_;
  std::unique_ptr<sim::Vehicle> vehicle_;
  std::unique_ptr<FlightController> fc_;
  std::array<double, 16> outputs_{};
  std::vector<RecordedEvent> events_;
  std::function<void(FlightHarness&)> hook_;
};

}  // namespace hilsim::autopilot::testing
