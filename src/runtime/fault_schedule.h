#pragma once
// Fault injection on a sim-time schedule: a scenario's `faults:` list (and
// the same faults asked for at run time through the control API) as the
// combined effect that holds at each sim time. Pure: no clock, no I/O; the
// vehicle session asks advance(t) at every exchange and applies state() to
// its vehicle when it changed, so a lockstep run injects each fault at the
// same simulation step every time.
//
//   faults:
//     - {vehicle: x500, at: 20, fault: gps_loss, for: 10}
//     - {at: 25, fault: motor_failure, motor: 2}            # one vehicle: no name needed
//     - {at: 12, fault: baro_drift, rate_m_s: 0.5, for: 30}
//
// Each entry: `fault` (the kind), `at` (sim seconds), `for` (seconds it
// lasts; left out: to the end of the run; a gust's is its length), and the
// kind's own keys:
//   gps_loss                       no HIL_GPS at all (the receiver is gone)
//   gps_jump      offset_m [n,e,d] the reported position jumps (default [10, 0, 0])
//   gps_jamming                    no fix, 100 m accuracy, noise x100
//   baro_stuck, mag_stuck          the sensor repeats its last reading
//   baro_drift    rate_m_s         pressure altitude walks off at this rate
//   imu_bias      accel_m_s2 [3], gyro_deg_s [3]   a bias step, body FRD
//   range_dropout, flow_dropout    no rangefinder return / flow quality 0
//   motor_failure motor (1..N)     the rotor stops
//   thrust_loss   motor, scale     the rotor gives `scale` (0..1) of its thrust
//   sensor_noise  scale            white noise of IMU, mag, baro, GPS times scale
//   wind_gust     wind_m_s [n,e,d] one 1-cosine gust peaking at this wind, `for` long (default 3 s)
//   wind_shift    wind_m_s [n,e,d] a step in the steady wind (shear, a front)
//   link_cut                       nothing sent to or read from the autopilot
// Overlapping faults combine: the noise scales multiply, offsets, biases and
// wind shifts add, any active loss/stuck/cut holds; the weakest thrust scale
// of a motor wins.
//
// Thread safety: none; the session's thread. Requests from other threads
// come through SessionControl::fault_requests.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/time.h"
#include "math/types.h"
#include "sim/sensor_faults.h"

namespace hilsim::runtime {

enum class FaultKind {
  kGpsLoss,
  kGpsJump,
  kGpsJamming,
  kBaroStuck,
  kBaroDrift,
  kMagStuck,
  kImuBias,
  kRangeDropout,
  kFlowDropout,
  kMotorFailure,
  kThrustLoss,
  kSensorNoise,
  kWindGust,
  kWindShift,
  kLinkCut,
};
const char* to_string(FaultKind kind);
// every kind's name, for error messages ("gps_loss, gps_jump, ...")
std::string fault_kind_names();

struct FaultSpec {
  FaultKind kind = FaultKind::kGpsLoss;
  double at_s = 0;
  double duration_s = 0;  // 0: to the end of the run (a gust: its length, 3 s when 0)
  int motor = 0;  // channel, from 0
  double value = 1;  // thrust_loss / sensor_noise scale; baro_drift rate (m/s)
  Vec3 vector = Vec3::Zero();  // gps_jump offset, imu_bias accel, wind vectors (NED / FRD)
  Vec3 vector2 = Vec3::Zero();  // imu_bias gyro (rad/s)
};

// One fault from YAML (or JSON, which is YAML): `fault` and its keys; `at` is
// required when `require_at`, else it defaults to `default_at_s` (a request
// at run time: now). `motor_count`: the vehicle's actuators (0: unchecked).
// Throws ConfigError naming the entry and the key.
FaultSpec parse_fault(const ConfigNode& node, bool require_at, double default_at_s, int motor_count);

// throws std::invalid_argument when a fault names a motor beyond `motor_count`
void check_fault_motors(const std::vector<FaultSpec>& faults, int motor_count);
// "gps_loss at 40 s for 20 s" (for listings)
std::string describe(const FaultSpec& fault);

struct FaultState {
  sim::SensorFaults sensors;
  bool gps_lost = false;
  std::uint32_t failed_motors = 0;  // bit i: channel i
  std::array<double, 16> thrust_scale{};  // per channel, 1 when healthy
  double noise_scale = 1.0;
  Vec3 wind_shift_ned_m_s = Vec3::Zero();
  bool link_cut = false;

  FaultState() { thrust_scale.fill(1.0); }
};

class FaultSchedule {
 public:
  FaultSchedule() = default;
  explicit FaultSchedule(std::vector<FaultSpec> faults);

  // a fault asked for while running (starts at its at_s, usually now)
  void add(const FaultSpec& fault);
  // every fault ends now (the ones still to come stay)
  void clear_active(double t_s);

  // to sim time t: true when the combined state changed since the last call;
  // each fault that started or ended on the way is passed to `on_edge`
  // (started true/false), a gust's start included (apply it then)
  template <typename OnEdge>
  bool advance(TimeNs t_ns, OnEdge&& on_edge);

  const FaultState& state() const { return state_; }
  const std::vector<FaultSpec>& faults() const { return faults_; }
  bool empty() const { return faults_.empty(); }

 private:
  static constexpr std::uint8_t kPending = 0, kActive = 1, kDone = 2;
  void recompute();
  void update_next_edge();

  std::vector<FaultSpec> faults_;
  std::vector<std::uint8_t> phase_;
  FaultState state_;
  double next_edge_s_ = 0;  // the earliest start or end still to come (inf: none)
};

template <typename OnEdge>
bool FaultSchedule::advance(TimeNs t_ns, OnEdge&& on_edge) {
  const double t = ns_to_s(t_ns);
  if (t < next_edge_s_ - 1e-9) return false;  // the common case: nothing due
  bool changed = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    // a gust is one event: its own model shapes it over its length
    const bool lasting = f.kind != FaultKind::kWindGust && f.duration_s > 0;
    if (phase_[i] == kPending && t >= f.at_s - 1e-9) {
      phase_[i] = f.kind == FaultKind::kWindGust ? kDone : kActive;
      on_edge(f, true);
      changed = true;
    }
    if (phase_[i] == kActive && lasting && t >= f.at_s + f.duration_s - 1e-9) {
      phase_[i] = kDone;
      on_edge(f, false);
      changed = true;
    }
  }
  if (changed) recompute();
  update_next_edge();
  return changed;
}

}  // namespace hilsim::runtime
