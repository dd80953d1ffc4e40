#include "world/world_sensors.h"

#include <algorithm>
#include <cmath>

#include "world/world_config.h"

namespace hilsim::world {
namespace {

double rate(const ConfigNode& n, double fallback, double sim_rate_hz) {
  const double r = n.get_double("rate_hz", fallback, 0.01, sim_rate_hz);
  const double ratio = sim_rate_hz / r;
  if (std::abs(ratio - std::round(ratio)) > 1e-9)
    n["rate_hz"].fail("the sim rate (" + std::to_string(sim_rate_hz) + " Hz) must be a whole multiple of it");
  return r;
}

// any unit vector perpendicular to d
Vec3 perpendicular(const Vec3& d) {
  const Vec3 a = std::abs(d.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  return d.cross(a).normalized();
}

}  // namespace

WorldSensorsConfig read_world_sensors_config(const ConfigNode& node, double sim_rate_hz) {
  WorldSensorsConfig c;
  if (!node.defined()) return c;
  node.expect_keys({"ranges", "lidar", "microphone", "areas", "detector", "seed"});
  const ConfigNode ranges = node["ranges"];
  if (ranges.defined()) {
    if (!ranges.is_sequence() || ranges.size() > WorldSensorsConfig::kMaxRanges)
      ranges.fail("expected a list of at most " + std::to_string(WorldSensorsConfig::kMaxRanges) + " rangefinders");
    for (std::size_t i = 0; i < ranges.size(); ++i) {
      const ConfigNode r = ranges[i];
      r.expect_keys({"name", "position_frd_m", "direction_frd", "min_m", "max_m", "cone_deg", "rays", "rate_hz",
                     "noise_m", "type"});
      RangeBeamConfig b;
      b.name = r.get_string("name", "range" + std::to_string(i));
      b.position_frd_m = config_vec3(r, "position_frd_m", b.position_frd_m);
      b.direction_frd = config_vec3(r, "direction_frd", b.direction_frd);
      if (b.direction_frd.norm() < 1e-6) r["direction_frd"].fail("expected a non-zero direction");
      b.direction_frd.normalize();
      b.min_m = r.get_double("min_m", b.min_m, 0.0, 1e4);
      b.max_m = r.get_double("max_m", b.max_m, b.min_m + 1e-3, 1e4);
      b.cone_deg = r.get_double("cone_deg", b.cone_deg, 0.0, 170.0);
      b.rays = static_cast<int>(r.get_int("rays", b.cone_deg > 0 ? 9 : 1, 1, 64));
      b.rate_hz = rate(r, b.rate_hz, sim_rate_hz);
      b.noise_m = r.get_double("noise_m", b.noise_m, 0.0, 10.0);
      b.ultrasound = r.get_choice("type", "laser", {"laser", "ultrasound"}) == "ultrasound";
      c.ranges.push_back(b);
    }
  }
  const ConfigNode l = node["lidar"];
  if (l.defined()) {
    l.expect_keys(
        {"beams", "fov_deg", "layers", "vertical_fov_deg", "rate_hz", "min_m", "max_m", "noise_m", "position_frd_m"});
    c.lidar.enabled = true;
    c.lidar.beams = static_cast<int>(l.get_int("beams", c.lidar.beams, 1, WorldSensorOutputs::kMaxSectors));
    c.lidar.fov_deg = l.get_double("fov_deg", c.lidar.fov_deg, 1.0, 360.0);
    c.lidar.layers = static_cast<int>(l.get_int("layers", 1, 1, 64));
    c.lidar.vertical_fov_deg = l.get_double("vertical_fov_deg", 0.0, 0.0, 180.0);
    if (c.lidar.layers > 1 && !(c.lidar.vertical_fov_deg > 0))
      l["layers"].fail("a lidar with several layers needs vertical_fov_deg > 0");
    c.lidar.rate_hz = rate(l, c.lidar.rate_hz, sim_rate_hz);
    c.lidar.min_m = l.get_double("min_m", c.lidar.min_m, 0.0, 1e4);
    c.lidar.max_m = l.get_double("max_m", c.lidar.max_m, c.lidar.min_m + 1e-3, 655.0);
    c.lidar.noise_m = l.get_double("noise_m", c.lidar.noise_m, 0.0, 10.0);
    c.lidar.position_frd_m = config_vec3(l, "position_frd_m", c.lidar.position_frd_m);
  }
  const ConfigNode m = node["microphone"];
  if (m.defined()) {
    m.expect_keys({"rate_hz", "noise_fraction"});
    c.microphone.enabled = true;
    c.microphone.rate_hz = rate(m, c.microphone.rate_hz, sim_rate_hz);
    c.microphone.noise_fraction = m.get_double("noise_fraction", c.microphone.noise_fraction, 0.0, 1.0);
  }
  const ConfigNode a = node["areas"];
  if (a.defined()) {
    a.expect_keys({"rate_hz"});
    c.areas.enabled = true;
    c.areas.rate_hz = rate(a, c.areas.rate_hz, sim_rate_hz);
  }
  const ConfigNode d = node["detector"];
  if (d.defined()) {
    d.expect_keys({"tag", "range_m", "rate_hz"});
    c.detector.enabled = true;
    c.detector.tag = d.required("tag").as<std::string>();
    c.detector.range_m = d.get_double("range_m", c.detector.range_m, 0.01, 1e4);
    c.detector.rate_hz = rate(d, c.detector.rate_hz, sim_rate_hz);
  }
  c.seed = static_cast<std::uint64_t>(node.get_int("seed", 1, 0, (1ll << 62)));
  return c;
}

WorldSensors::WorldSensors(const WorldSensorsConfig& config, double sim_rate_hz, const World& world)
    : config_(config), sim_rate_hz_(sim_rate_hz), rng_(config.seed) {
  sounds_ = std::min<std::size_t>(world.config().sounds.size(), WorldSensorOutputs::kMaxSounds);
  areas_ = std::min<std::size_t>(world.config().areas.size(), WorldSensorOutputs::kMaxAreas);
  any_ = !config_.ranges.empty() || config_.lidar.enabled || config_.microphone.enabled || config_.areas.enabled ||
         config_.detector.enabled;
  for (const RangeBeamConfig& b : config_.ranges) {
    std::vector<Vec3> rays{b.direction_frd};
    if (b.rays > 1) {
      // the other rays fill the cone evenly (a sunflower pattern in its disc)
      const double half = 0.5 * b.cone_deg * kDegToRad;
      const Vec3 u = perpendicular(b.direction_frd), v = b.direction_frd.cross(u);
      const int n = b.rays - 1;
      const double golden = kPi * (3.0 - std::sqrt(5.0));
      for (int k = 0; k < n; ++k) {
        const double theta = half * std::sqrt((k + 1.0) / n), phi = golden * k;
        rays.push_back((std::cos(theta) * b.direction_frd + std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * v))
                           .normalized());
      }
    }
    beam_rays_.push_back(std::move(rays));
  }
}

bool WorldSensors::due(std::uint64_t step, double rate_hz) const {
  const auto every = static_cast<std::uint64_t>(std::llround(sim_rate_hz_ / rate_hz));
  return every <= 1 || step % every == 0;
}

const WorldSensorOutputs& WorldSensors::update(std::uint64_t step, TimeNs t_ns, const sim::RigidBodyState& x,
                                               const VehicleWorld& view) {
  out_.t_ns = t_ns;
  const Mat3 R = x.q_ned_body.normalized().toRotationMatrix();
  for (std::size_t i = 0; i < config_.ranges.size(); ++i) {
    WorldSensorOutputs::Range& r = out_.ranges[i];
    const RangeBeamConfig& b = config_.ranges[i];
    r.updated = due(step, b.rate_hz);
    if (!r.updated) continue;
    const Vec3 origin = x.p_ned_m + R * b.position_frd_m;
    double best = -1;
    for (const Vec3& d : beam_rays_[i]) {
      const auto hit = view.raycast(origin, R * d, b.max_m);
      if (hit && (best < 0 || *hit < best)) best = *hit;
    }
    r.valid = best >= b.min_m;
    r.distance_m = r.valid ? std::clamp(best + rng_.gaussian(b.noise_m), b.min_m, b.max_m) : 0.0;
  }
  out_.lidar_updated = config_.lidar.enabled && due(step, config_.lidar.rate_hz);
  if (out_.lidar_updated) {
    const LidarConfig& l = config_.lidar;
    const Vec3 origin = x.p_ned_m + R * l.position_frd_m;
    // level scan: the beams turn with the vehicle's heading only (a gimballed 2D lidar)
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const double width = l.fov_deg / l.beams;
    for (int k = 0; k < l.beams; ++k) {
      const double a = yaw + (-0.5 * l.fov_deg + (k + 0.5) * width) * kDegToRad;
      double best = -1.0;
      for (int j = 0; j < l.layers; ++j) {
        // elevation, up positive; NED z is down
        const double el =
            l.layers > 1 ? (-0.5 * l.vertical_fov_deg + l.vertical_fov_deg * j / (l.layers - 1)) * kDegToRad : 0.0;
        const auto hit =
            view.raycast(origin, Vec3(std::cos(a) * std::cos(el), std::sin(a) * std::cos(el), -std::sin(el)), l.max_m);
        if (hit && *hit >= l.min_m && (best < 0 || *hit < best)) best = *hit;
      }
      out_.lidar_m[static_cast<std::size_t>(k)] =
          best >= 0 ? std::clamp(best + rng_.gaussian(l.noise_m), l.min_m, l.max_m) : -1.0;
    }
  }
  out_.microphone_updated = config_.microphone.enabled && due(step, config_.microphone.rate_hz);
  if (out_.microphone_updated)
    for (std::size_t i = 0; i < sounds_; ++i)
      out_.sound_w_m2[i] = std::max(
          0.0, view.sound_intensity_w_m2(i, x.p_ned_m) * (1.0 + rng_.gaussian(config_.microphone.noise_fraction)));
  out_.areas_updated = config_.areas.enabled && due(step, config_.areas.rate_hz);
  out_.entered = out_.left = 0;
  if (out_.areas_updated) {
    std::uint32_t inside = 0;
    for (std::size_t i = 0; i < areas_; ++i)
      if (view.inside_area(i, x.p_ned_m)) inside |= 1u << i;
    out_.entered = inside & ~out_.inside;
    out_.left = out_.inside & ~inside;
    out_.inside = inside;
  }
  out_.detector_updated = config_.detector.enabled && due(step, config_.detector.rate_hz);
  if (out_.detector_updated) {
    const auto d = view.nearest_tagged_m(config_.detector.tag, x.p_ned_m);
    out_.detected = d && *d <= config_.detector.range_m;
    out_.detector_distance_m = out_.detected ? *d : 0.0;
    out_.detector_strength = out_.detected ? 1.0 - *d / config_.detector.range_m : 0.0;
  }
  return out_;
}

}  // namespace hilsim::world
