#include "runtime/fault_schedule.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace hilsim::runtime {
namespace {

struct KindName {
  FaultKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {
    {FaultKind::kGpsLoss, "gps_loss"},         {FaultKind::kGpsJump, "gps_jump"},
    {FaultKind::kGpsJamming, "gps_jamming"},   {FaultKind::kBaroStuck, "baro_stuck"},
    {FaultKind::kBaroDrift, "baro_drift"},     {FaultKind::kMagStuck, "mag_stuck"},
    {FaultKind::kImuBias, "imu_bias"},         {FaultKind::kRangeDropout, "range_dropout"},
    {FaultKind::kFlowDropout, "flow_dropout"}, {FaultKind::kMotorFailure, "motor_failure"},
    {FaultKind::kThrustLoss, "thrust_loss"},   {FaultKind::kSensorNoise, "sensor_noise"},
    {FaultKind::kWindGust, "wind_gust"},       {FaultKind::kWindShift, "wind_shift"},
    {FaultKind::kLinkCut, "link_cut"},
};

Vec3 vec3(const ConfigNode& node, const std::string& key, const Vec3& fallback, double limit) {
  const std::vector<double> v = node.get_vector(key, 3, {fallback.x(), fallback.y(), fallback.z()});
  for (double x : v)
    if (!(std::abs(x) <= limit)) node[key].fail("each component must be within ±" + std::to_string(limit));
  return Vec3(v[0], v[1], v[2]);
}

}  // namespace

const char* to_string(FaultKind kind) {
  for (const KindName& k : kKinds)
    if (k.kind == kind) return k.name;
  return "?";
}

std::string fault_kind_names() {
  std::string s;
  for (const KindName& k : kKinds) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

FaultSpec parse_fault(const ConfigNode& node, bool require_at, double default_at_s, int motor_count) {
  if (!node.is_map()) node.fail("expected a map: {fault: KIND, at: SECONDS, ...}");
  const std::string name = node.required("fault").as<std::string>();
  FaultSpec f;
  bool known = false;
  for (const KindName& k : kKinds)
    if (name == k.name) f.kind = k.kind, known = true;
  if (!known) node["fault"].fail("unknown fault '" + name + "': " + fault_kind_names());

  std::vector<std::string> keys = {"fault", "at", "for", "vehicle"};
  auto allow = [&](std::initializer_list<const char*> more) { keys.insert(keys.end(), more.begin(), more.end()); };
  const double max_s = 1e7;
  f.at_s = require_at ? node.require_double("at", 0, max_s) : node.get_double("at", default_at_s, 0, max_s);
  f.duration_s = node.get_double("for", 0, 0, max_s);
  auto motor = [&](bool required) {
    const long long hi = motor_count > 0 ? motor_count : 16;
    if (required) (void)node.required("motor");
    f.motor = static_cast<int>(node.get_int("motor", 1, 1, hi) - 1);
  };
  switch (f.kind) {
    case FaultKind::kGpsJump:
      allow({"offset_m"});
      f.vector = vec3(node, "offset_m", Vec3(10, 0, 0), 1e5);
      break;
    case FaultKind::kBaroDrift:
      allow({"rate_m_s"});
      f.value = node.get_double("rate_m_s", 0.5, -100, 100);
      break;
    case FaultKind::kImuBias:
      allow({"accel_m_s2", "gyro_deg_s"});
      f.vector = vec3(node, "accel_m_s2", Vec3::Zero(), 100);
      f.vector2 = vec3(node, "gyro_deg_s", Vec3::Zero(), 1000) * kDegToRad;
      if (f.vector.isZero(0) && f.vector2.isZero(0)) node.fail("imu_bias needs accel_m_s2 or gyro_deg_s");
      break;
    case FaultKind::kMotorFailure:
      allow({"motor"});
      motor(true);
      break;
    case FaultKind::kThrustLoss:
      allow({"motor", "scale"});
      motor(true);
      f.value = node.get_double("scale", 0.5, 0, 1);
      break;
    case FaultKind::kSensorNoise:
      allow({"scale"});
      f.value = node.get_double("scale", 10, 0, 1000);
      break;
    case FaultKind::kWindGust:
      allow({"wind_m_s"});
      f.vector = vec3(node, "wind_m_s", Vec3(0, 8, 0), 100);
      if (f.duration_s == 0) f.duration_s = 3;
      if (f.duration_s > 600) node["for"].fail("a gust lasts at most 600 s");
      break;
    case FaultKind::kWindShift:
      allow({"wind_m_s"});
      f.vector = vec3(node, "wind_m_s", Vec3(0, 5, 0), 100);
      break;
    default:
      break;
  }
  node.expect_keys(keys);
  return f;
}

void check_fault_motors(const std::vector<FaultSpec>& faults, int motor_count) {
  for (const FaultSpec& f : faults)
    if ((f.kind == FaultKind::kMotorFailure || f.kind == FaultKind::kThrustLoss) && f.motor >= motor_count)
      throw std::invalid_argument(std::string("fault ") + to_string(f.kind) + " at " + std::to_string(f.at_s) +
                                  " s names motor " + std::to_string(f.motor + 1) + ", but the model has " +
                                  std::to_string(motor_count));
}

std::string describe(const FaultSpec& f) {
  char line[160];
  if (f.duration_s > 0)
    std::snprintf(line, sizeof line, "%s at %.3g s for %.3g s", to_string(f.kind), f.at_s, f.duration_s);
  else
    std::snprintf(line, sizeof line, "%s at %.3g s", to_string(f.kind), f.at_s);
  return line;
}

FaultSchedule::FaultSchedule(std::vector<FaultSpec> faults)
    : faults_(std::move(faults)), phase_(faults_.size(), kPending) {
  update_next_edge();
}

void FaultSchedule::add(const FaultSpec& fault) {
  faults_.push_back(fault);
  phase_.push_back(kPending);
  update_next_edge();
}

void FaultSchedule::clear_active(double t_s) {
  for (std::size_t i = 0; i < faults_.size(); ++i)
    if (phase_[i] == kActive || (phase_[i] == kPending && faults_[i].at_s <= t_s)) phase_[i] = kDone;
  recompute();
  update_next_edge();
}

void FaultSchedule::recompute() {
  FaultState s;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (phase_[i] != kActive) continue;
    const FaultSpec& f = faults_[i];
    switch (f.kind) {
      case FaultKind::kGpsLoss:
        s.gps_lost = true;
        break;
      case FaultKind::kGpsJump:
        s.sensors.gps_offset_ned_m += f.vector;
        break;
      case FaultKind::kGpsJamming:
        s.sensors.gps_jamming = true;
        break;
      case FaultKind::kBaroStuck:
        s.sensors.baro_stuck = true;
        break;
      case FaultKind::kBaroDrift:
        s.sensors.baro_drift_m_s += f.value;
        break;
      case FaultKind::kMagStuck:
        s.sensors.mag_stuck = true;
        break;
      case FaultKind::kImuBias:
        s.sensors.accel_bias_frd_m_s2 += f.vector;
        s.sensors.gyro_bias_frd_rad_s += f.vector2;
        break;
      case FaultKind::kRangeDropout:
        s.sensors.range_dropout = true;
        break;
      case FaultKind::kFlowDropout:
        s.sensors.flow_dropout = true;
        break;
      case FaultKind::kMotorFailure:
        s.failed_motors |= 1u << f.motor;
        break;
      case FaultKind::kThrustLoss: {
        double& k = s.thrust_scale[static_cast<std::size_t>(f.motor)];
        k = std::min(k, f.value);
        break;
      }
      case FaultKind::kSensorNoise:
        s.noise_scale *= f.value;
        break;
      case FaultKind::kWindGust:
        break;  // an event, not a state
      case FaultKind::kWindShift:
        s.wind_shift_ned_m_s += f.vector;
        break;
      case FaultKind::kLinkCut:
        s.link_cut = true;
        break;
    }
  }
  state_ = s;
}

void FaultSchedule::update_next_edge() {
  double next = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (phase_[i] == kPending)
      next = std::min(next, f.at_s);
    else if (phase_[i] == kActive && f.kind != FaultKind::kWindGust && f.duration_s > 0)
      next = std::min(next, f.at_s + f.duration_s);
  }
  next_edge_s_ = next;
}

}  // namespace hilsim::runtime
