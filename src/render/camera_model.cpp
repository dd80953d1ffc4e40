#include "render/camera_model.h"

#include <algorithm>
#include <cmath>

#include "math/random.h"

#include "world/world_config.h"

#include "math/rotation.h"

namespace hilsim::render {
namespace {

Mat3 rot(const Vec3& rpy_deg) {
  return quat_from_euler({rpy_deg.x() * kDegToRad, rpy_deg.y() * kDegToRad, rpy_deg.z() * kDegToRad})
      .toRotationMatrix();
}

}  // namespace

bool camera_due(double rate_hz, double sim_rate_hz, std::uint64_t step) {
  if (step == 0) return false;
  const auto n = [&](std::uint64_t k) {
    return static_cast<std::uint64_t>(std::floor(static_cast<double>(k) * rate_hz / sim_rate_hz + 1e-9));
  };
  return n(step) > n(step - 1);
}

CameraConfig with_fov(CameraConfig c, double vertical_fov_deg) {
  c.fy = 0.5 * c.height / std::tan(0.5 * vertical_fov_deg * kDegToRad);
  c.fx = c.fy;
  c.cx = 0.5 * c.width;
  c.cy = 0.5 * c.height;
  return c;
}

CameraConfig read_camera_config(const ConfigNode& n, double sim_rate_hz) {
  n.expect_keys({"name",
                 "width",
                 "height",
                 "fov_deg",
                 "fx",
                 "fy",
                 "cx",
                 "cy",
                 "rate_hz",
                 "position_frd_m",
                 "rpy_deg",
                 "gimbal",
                 "depth",
                 "near_m",
                 "far_m",
                 "shm",
                 "udp",
                 "video",
                 "video_bitrate_kbps",
                 "noise_std",
                 "distortion",
                 "capture_dir",
                 "jpeg_quality"});
  CameraConfig c;
  c.name = n.get_string("name", c.name);
  c.width = static_cast<int>(n.get_int("width", c.width, 16, 4096));
  c.height = static_cast<int>(n.get_int("height", c.height, 16, 4096));
  if (n.has("fx") || n.has("fy")) {
    if (n.has("fov_deg")) n["fov_deg"].fail("give fov_deg or fx/fy/cx/cy, not both");
    c.fx = n.require_double("fx", 1.0, 1e6);
    c.fy = n.get_double("fy", c.fx, 1.0, 1e6);
    if (std::abs(c.fx - c.fy) > 1e-6 * c.fx) n["fy"].fail("the renderer has square pixels: fy must equal fx");
    c.cx = n.get_double("cx", 0.5 * c.width, 0.0, c.width);
    c.cy = n.get_double("cy", 0.5 * c.height, 0.0, c.height);
  } else {
    c = with_fov(c, n.get_double("fov_deg", 60.0, 1.0, 170.0));
  }
  // any rate up to the sim rate: a frame is taken at the first step at or after each 1/rate
  c.rate_hz = n.get_double("rate_hz", c.rate_hz, 0.1, sim_rate_hz);
  c.position_frd_m = world::config_vec3(n, "position_frd_m", c.position_frd_m);
  c.rpy_deg = world::config_vec3(n, "rpy_deg", c.rpy_deg);
  const ConfigNode g = n["gimbal"];
  if (g.defined()) {
    g.expect_keys({"mode", "roll_deg", "pitch_deg", "yaw_deg"});
    c.stabilized = g.get_choice("mode", "stabilized", {"fixed", "stabilized"}) == "stabilized";
    c.gimbal_rpy_deg = Vec3(g.get_double("roll_deg", 0, -180, 180), g.get_double("pitch_deg", -90, -180, 180),
                            g.get_double("yaw_deg", 0, -180, 180));
  }
  const std::string depth = n.get_choice("depth", "none", {"none", "float32", "uint16_mm"});
  c.depth = depth == "none" ? DepthFormat::kNone : depth == "float32" ? DepthFormat::kFloat32 : DepthFormat::kUint16Mm;
  c.near_m = n.get_double("near_m", c.near_m, 1e-4, 100.0);
  c.far_m = n.get_double("far_m", c.far_m, c.near_m * 2, 1e6);
  c.noise_std = n.get_double("noise_std", c.noise_std, 0.0, 100.0);
  if (n.has("distortion")) {
    const ConfigNode d = n["distortion"];
    const std::vector<double> k = n.get_vector("distortion", 4, {0, 0, 0, 0});  // k1 k2 p1 p2
    for (std::size_t i = 0; i < 4; ++i) c.distortion[i] = k[i];
    // beyond these the model folds back on itself inside a normal field of view
    if (std::abs(c.distortion[0]) > 1.0 || std::abs(c.distortion[1]) > 1.0 || std::abs(c.distortion[2]) > 0.1 ||
        std::abs(c.distortion[3]) > 0.1)
      d.fail("expected |k1|, |k2| <= 1 and |p1|, |p2| <= 0.1");
  }
  c.capture_dir = n.get_string("capture_dir", c.capture_dir);
  if (c.capture_dir.empty()) n["capture_dir"].fail("expected a directory");
  c.jpeg_quality = static_cast<int>(n.get_int("jpeg_quality", c.jpeg_quality, 1, 100));
  c.shm = n.get_bool("shm", true);
  c.udp = n.get_string("udp", "");
  if (!c.udp.empty() && c.udp.rfind(':') == std::string::npos) n["udp"].fail("expected host:port");
  c.video = n.get_string("video", "");
  if (!c.video.empty() && c.video.rfind(':') == std::string::npos)
    n["video"].fail("expected host:port (QGroundControl: 5600)");
  c.video_bitrate_kbps = static_cast<int>(n.get_int("video_bitrate_kbps", c.video_bitrate_kbps, 100, 100000));
  if (c.name.find_first_of("/ \t") != std::string::npos) n["name"].fail("a camera name has no '/' or spaces");
  return c;
}

std::vector<CameraConfig> read_cameras(const ConfigNode& list, double sim_rate_hz) {
  std::vector<CameraConfig> out;
  if (!list.defined()) return out;
  if (!list.is_sequence() || list.size() > 8) list.fail("expected a list of at most 8 cameras");
  for (std::size_t i = 0; i < list.size(); ++i) {
    out.push_back(read_camera_config(list[i], sim_rate_hz));
    for (std::size_t j = 0; j + 1 < out.size(); ++j)
      if (out[j].name == out.back().name) list[i]["name"].fail("duplicate camera name '" + out.back().name + "'");
  }
  return out;
}

void add_pixel_noise(std::uint8_t* data, std::size_t n, double std_grey, std::uint64_t seed) {
  if (!(std_grey > 0) || n == 0) return;
  // 64 Ki standard normal deviates in 1/256 units, made once
  constexpr std::size_t kTable = 1u << 16;
  static const std::vector<std::int16_t> table = [] {
    std::vector<std::int16_t> t(kTable);
    Rng rng(0x5eed);
    for (auto& v : t) v = static_cast<std::int16_t>(std::lround(std::clamp(rng.gaussian(), -8.0, 8.0) * 256.0));
    return t;
  }();
  const std::int32_t scale = static_cast<std::int32_t>(std::lround(std_grey * 256.0));
  Rng rng(seed);
  // a new random offset into the table for every block of 1 KiB
  for (std::size_t start = 0; start < n; start += 1024) {
    std::size_t k = static_cast<std::size_t>(rng.next_u64() & (kTable - 1));
    const std::size_t end = std::min(n, start + 1024);
    for (std::size_t i = start; i < end; ++i, k = (k + 1) & (kTable - 1)) {
      const std::int32_t v = data[i] + ((table[k] * scale + (1 << 15)) >> 16);
      data[i] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  }
}

Mat3 camera_rotation_ned(const CameraConfig& c, const Quat& q_ned_body) {
  const Mat3 R = q_ned_body.normalized().toRotationMatrix();
  if (!c.stabilized) return R * rot(c.rpy_deg);
  // hold roll and pitch in the Earth frame, yaw relative to the heading
  const double heading = std::atan2(R(1, 0), R(0, 0));
  return rot(Vec3(c.gimbal_rpy_deg.x(), c.gimbal_rpy_deg.y(), c.gimbal_rpy_deg.z() + heading / kDegToRad));
}

Vec3 camera_position_ned(const CameraConfig& c, const Vec3& p, const Quat& q) {
  return p + q.normalized() * c.position_frd_m;
}

std::optional<Eigen::Vector2d> project(const CameraConfig& c, const Vec3& cam_p, const Mat3& R_ned_cam,
                                       const Vec3& pt) {
  const Vec3 x = R_ned_cam.transpose() * (pt - cam_p);
  if (x.x() <= 1e-9) return std::nullopt;
  const Eigen::Vector2d d = distort_normalized(c, Eigen::Vector2d(x.y() / x.x(), x.z() / x.x()));
  return Eigen::Vector2d(c.cx + c.fx * d.x(), c.cy + c.fy * d.y());
}

Eigen::Vector2d distort_normalized(const CameraConfig& c, const Eigen::Vector2d& ab) {
  const auto [k1, k2, p1, p2] = c.distortion;
  const double a = ab.x(), b = ab.y(), r2 = a * a + b * b, radial = 1.0 + k1 * r2 + k2 * r2 * r2;
  return Eigen::Vector2d(a * radial + 2.0 * p1 * a * b + p2 * (r2 + 2.0 * a * a),
                         b * radial + p1 * (r2 + 2.0 * b * b) + 2.0 * p2 * a * b);
}

}  // namespace hilsim::render
