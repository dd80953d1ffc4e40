#include "companion/companion_node.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera_client/frame_format.h"
#include "camera_client/shm_ring.h"
#include "camera_client/udp_frames.h"
#include "common/stats.h"
#include "companion/pad_detector.h"
#include "companion/vehicle_link.h"
#include "io/clock.h"
#include "io/endpoint_spec.h"
#include "io/reactor.h"
#include "mavlink/enums.h"
#include "mavlink/messages.h"
#include "router/mavlink_endpoint.h"
#include "math/rotation.h"

namespace hilsim::companion {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

double parse_number(const std::string& opt, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo || x > hi)
    throw std::invalid_argument(opt + ": '" + v + "' is not a number in " + std::to_string(lo) + ".." +
                                std::to_string(hi));
  return x;
}

std::vector<double> parse_list(const std::string& opt, const std::string& v, std::size_t n) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= v.size()) {
    const std::size_t comma = v.find(',', start);
    out.push_back(parse_number(opt, v.substr(start, comma - start), -1e6, 1e6));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != n)
    throw std::invalid_argument(opt + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + v + "'");
  return out;
}

// a frame's camera source: shared memory (opened when it appears) or UDP
class FrameSource {
 public:
  explicit FrameSource(const std::string& spec) : spec_(spec) {
    if (spec.rfind("shm:", 0) == 0) {
      shm_name_ = spec.substr(4);
    } else if (spec.rfind("udp:", 0) == 0) {
      const std::string hp = spec.substr(4);
      const auto colon = hp.rfind(':');
      if (colon == std::string::npos)
        throw std::invalid_argument("--camera: expected udp:HOST:PORT, got '" + spec + "'");
      udp_ = std::make_unique<camera::UdpFrameReceiver>(
          hp.substr(0, colon), static_cast<std::uint16_t>(parse_number("--camera", hp.substr(colon + 1), 1, 65535)));
    } else {
      throw std::invalid_argument("--camera: expected shm:/NAME or udp:HOST:PORT, got '" + spec + "'");
    }
  }
  bool next(camera::FrameHeader& h, std::vector<std::uint8_t>& px) {
    if (udp_) return udp_->receive(h, px, 0);
    if (!shm_) {
      try {
        shm_ = std::make_unique<camera::ShmFrameReader>(shm_name_);
      } catch (const std::exception&) {
        return false;  // not there yet: the simulator has not started
      }
    }
    if (shm_->read_newest(h, px)) {
      last_frame_ = std::chrono::steady_clock::now();
      return true;
    }
    // no frame for a while: is the simulator that wrote this ring gone, and a new one
    // writing its own? (a crashed one leaves its ring behind)
    const auto now = std::chrono::steady_clock::now();
    if (now - last_frame_ > std::chrono::milliseconds(500) && now - last_check_ > std::chrono::milliseconds(500)) {
      last_check_ = now;
      if (shm_->replaced()) {
        std::fprintf(stderr, "hilsim-companion: camera ring %s was replaced or removed: reopening\n",
                     shm_name_.c_str());
        shm_.reset();
      }
    }
    return false;
  }
  std::uint64_t skipped() const { return shm_ ? shm_->skipped() : (udp_ ? udp_->lost_frames() : 0); }
  bool open() const { return udp_ || shm_; }
  const std::string& spec() const { return spec_; }

 private:
  std::string spec_, shm_name_;
  std::unique_ptr<camera::ShmFrameReader> shm_;
  std::unique_ptr<camera::UdpFrameReceiver> udp_;
  std::chrono::steady_clock::time_point last_frame_{}, last_check_{};
};

void save_snapshot(const std::string& path, const camera::FrameHeader& h, const std::vector<std::uint8_t>& px,
                   const PadDetection& d, const char* caption) {
  cv::Mat rgb(static_cast<int>(h.height), static_cast<int>(h.width), CV_8UC3, const_cast<std::uint8_t*>(px.data()),
              h.stride);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (d.found) {
    const cv::Point2d c(d.u - 0.5, d.v - 0.5);  // OpenCV's pixel centres
    cv::ellipse(bgr, cv::RotatedRect(c, cv::Size2d(2 * d.outer_a_px, 2 * d.outer_b_px), 0), cv::Scalar(0, 0, 255), 2);
    cv::drawMarker(bgr, c, cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 24, 2);
  }
  cv::putText(bgr, caption, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 255), 2);
  cv::imwrite(path, bgr);
}

class Companion {
 public:
  explicit Companion(const CompanionOptions& o) : o_(o), source_(o.camera), guidance_(o.guidance), link_(191) {
    io::EndpointSpec spec = io::parse_endpoint_spec(o.mavlink);
    spec.name = "vehicle";
    vehicle_ = std::make_unique<router::MavlinkEndpoint>(reactor_, io::make_endpoint(reactor_, spec),
                                                         [this](const mavlink::Frame& f, TimeNs) { on_frame(f); });
    if (!o.log_path.empty()) {
      log_ = std::fopen(o.log_path.c_str(), "w");
      if (!log_) throw std::runtime_error("--log: cannot create '" + o.log_path + "'");
      std::fputs(
          "frame_id,sim_time_s,found,u_px,v_px,edges,confidence,detect_ms,l_image_ms,released_ms,pad_n_m,pad_e_m,pad_d_"
          "m,vehicle_n_m,vehicle_e_m,vehicle_d_m,phase\n",
          log_);
    }
    t0_ns_ = io::monotonic_now_ns();
  }
  ~Companion() {
    if (log_) std::fclose(log_);
  }

  int run() {
    say("companion: camera %s, MAVLink %s, guidance %s, pad radius %.2f m%s", source_.spec().c_str(),
        vehicle_->endpoint().description().c_str(), to_string(o_.guidance.method), o_.pad_radius_m,
        o_.cpu_cap < 1.0 ? (", CPU cap " + std::to_string(o_.cpu_cap)).c_str() : "");
    reactor_.add_timer(2 * kNsPerMs, [this] { poll_frames(); });
    reactor_.add_timer(50 * kNsPerMs, [this] { guide(); });
    reactor_.add_timer(kNsPerS, [this] { second(); });
    reactor_.add_timer(20 * kNsPerMs, [this] {
      if (g_stop.load() || done_) reactor_.stop();
    });
    reactor_.run();
    summary();
    return 0;
  }

 private:
  template <class... A>
  void say(const char* fmt, A... a) const {
    if (o_.quiet) return;
    std::fprintf(stderr, "hilsim-companion[%d] ", o_.instance);
    std::fprintf(stderr, fmt, a...);
    std::fputc('\n', stderr);
  }
  void send(const mavlink::Frame& f) { vehicle_->send(f); }

  void on_frame(const mavlink::Frame& f) {
    const bool was_heard = link_.telemetry().heard;
    link_.handle(f);
    const VehicleTelemetry& t = link_.telemetry();
    if (!was_heard && t.heard) {
      say("vehicle heard: system %u (autopilot type %u)", t.sysid, t.autopilot);
      send(link_.heartbeat());
      // the estimate at the camera's pace (PX4's onboard link streams less by default)
      send(link_.message_interval(mavlink::AttitudeQuaternion::kId, 50));
      send(link_.message_interval(mavlink::LocalPositionNed::kId, 50));
    }
    if (t.armed) was_armed_ = true;
    if (was_armed_ && !t.armed && t.landed_state == 1 && !landed_reported_) {
      landed_reported_ = true;
      say("vehicle landed and disarmed");
      if (o_.exit_when_landed) done_ = true;
    }
    for (const std::string& s : link_.take_status_texts()) say("autopilot: %s", s.c_str());
  }

  void poll_frames() {
    const TimeNs now = io::monotonic_now_ns();
    if (pending_ && now >= release_ns_) release(now);
    if (pending_) {
      // busy with the last frame: a slower computer would not have looked at these
      camera::FrameHeader h;
      while (source_.next(h, scratch_)) ++busy_skipped_;
      return;
    }
    if (!source_.next(header_, pixels_)) return;
    if (header_.format != camera::PixelFormat::kRgb8) return;
    if (!intrinsics_for(header_)) {
      ++uncalibrated_;
      return;
    }
    const double l_image_ms = static_cast<double>(camera::wall_clock_ns() - header_.wall_time_ns) / 1e6;
    const double sim_s = static_cast<double>(header_.sim_time_ns) * 1e-9;
    ++frames_;
    l_image_ms_.add(l_image_ms);
    if (o_.max_rate_hz > 0 && sim_s < next_process_s_) {
      ++rate_skipped_;
      return;
    }
    next_process_s_ = std::max(next_process_s_ + 1.0 / std::max(o_.max_rate_hz, 1e-6), sim_s);
    const TimeNs t_start = io::monotonic_now_ns();
    detection_ = detector_.detect(pixels_.data(), static_cast<int>(header_.width), static_cast<int>(header_.height),
                                  static_cast<int>(header_.stride), expected_radius_px(sim_s));
    const TimeNs t_end = io::monotonic_now_ns();
    detect_ms_ = static_cast<double>(t_end - t_start) / 1e6;
    detect_stats_.add(detect_ms_);
    ++processed_;
    last_l_image_ms_ = l_image_ms;
    pending_ = true;
    // a capped computer takes 1 / cap as long for the same work
    release_ns_ = t_start + static_cast<TimeNs>(static_cast<double>(t_end - t_start) / o_.cpu_cap);
    if (now >= release_ns_) release(io::monotonic_now_ns());
  }

  // close to the pad, how large its rim should look: from the last fix and
  // the autopilot's height now (the detector then needs fewer rings)
  double expected_radius_px(double sim_s) const {
    if (!have_fix_ || sim_s - last_fix_s_ > 2.0) return 0;
    const std::optional<VehicleEstimate> est = link_.estimate_at(static_cast<std::uint64_t>(sim_s * 1e6));
    if (!est) return 0;
    const double depth_m = last_fix_ned_m_.z() - (est->p_ned_m + est->q_ned_body * o_.mount.position_frd_m).z();
    if (!(depth_m > 0.05) || depth_m > kTrackingDepthM) return 0;
    const std::optional<CameraIntrinsics> k = intrinsics_for(header_);
    return k ? k->fx * o_.pad_radius_m / depth_m : 0.0;
  }

  void release(TimeNs now) {
    pending_ = false;
    const std::uint64_t t_us = static_cast<std::uint64_t>(header_.sim_time_ns / 1000);
    const double t_s = static_cast<double>(t_us) * 1e-6;
    const double released_ms = static_cast<double>(now - t0_ns_) / 1e6;
    const CameraIntrinsics k = intrinsics_for(header_).value_or(CameraIntrinsics{});
    const bool found = detection_.found && detection_.confidence >= o_.min_confidence;
    std::optional<Vec3> pad;
    const std::optional<VehicleEstimate> est = o_.pair_at_capture ? link_.estimate_at(t_us) : link_.latest();
    if (found && est) pad = pad_in_local_ned_m(detection_, k, o_.mount, o_.pad_radius_m, est->p_ned_m, est->q_ned_body);
    if (found) ++detected_;
    if (pad) {
      have_fix_ = true;
      last_fix_s_ = t_s;
      last_fix_ned_m_ = *pad;
      guidance_.on_pad(t_s, *pad);
      const double distance = (*pad - est->p_ned_m).norm();
      if (o_.guidance.method == GuidanceMethod::kLandingTarget && link_.telemetry().heard) {
        const double size = 2.0 * std::atan2(o_.pad_radius_m, std::max(distance, 0.1));
        send(link_.landing_target(t_us, *pad, distance, size));
        ++targets_sent_;
      }
      const double height = pad->z() - est->p_ned_m.z();
      if (!o_.snapshot_dir.empty() && snapshot_k_ < o_.snapshots && height < next_snapshot_height_) {
        char path[512], caption[128];
        std::snprintf(path, sizeof path, "%s/frame_%02d_%04.1fm.png", o_.snapshot_dir.c_str(), snapshot_k_, height);
        std::snprintf(caption, sizeof caption, "t %.2f s  h %.1f m  pad (%.1f, %.1f) px  conf %.2f", t_s, height,
                      detection_.u, detection_.v, detection_.confidence);
        save_snapshot(path, header_, pixels_, detection_, caption);
        ++snapshot_k_;
        next_snapshot_height_ = height * 0.55;
      }
    }
    if (!first_seen_ && pad) {
      first_seen_ = true;
      say("pad in view at sim %.2f s: (%.2f, %.2f, %.2f) m local NED, %d rings, confidence %.2f", t_s, pad->x(),
          pad->y(), pad->z(), detection_.edges, detection_.confidence);
    }
    if (log_) {
      const Vec3 p = pad.value_or(Vec3::Constant(NAN));
      const Vec3 v = est ? est->p_ned_m : Vec3::Constant(NAN);
      std::fprintf(log_, "%llu,%.4f,%d,%.3f,%.3f,%d,%.3f,%.3f,%.3f,%.1f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%s\n",
                   static_cast<unsigned long long>(header_.frame_id), t_s, found ? 1 : 0, detection_.u, detection_.v,
                   detection_.edges, detection_.confidence, detect_ms_, last_l_image_ms_, released_ms, p.x(), p.y(),
                   p.z(), v.x(), v.y(), v.z(), to_string(guidance_.phase()));
    }
  }

  void guide() {
    const VehicleTelemetry& t = link_.telemetry();
    if (!t.heard) return;
    const std::optional<VehicleEstimate> est = link_.latest();
    if (!est) return;
    LandingGuidance::Vehicle v;
    v.t_s = static_cast<double>(t.time_us) * 1e-6;
    v.p_ned_m = est->p_ned_m;
    v.v_ned_m_s = est->v_ned_m_s;
    v.yaw_rad = euler_from_quat(est->q_ned_body).yaw_rad;
    v.armed = t.armed;
    v.in_air = t.landed_state == 2 || t.landed_state == 0;
    v.at_last_item = t.mission_total > 0 && t.mission_seq == t.mission_total - 1 && t.custom_mode == kPx4ModeMission;
    const LandingGuidance::Output out = guidance_.update(v);
    if (out.event) say("guidance: %s (sim %.2f s)", out.event, v.t_s);
    if (out.setpoint) send(link_.position_target(t.time_us, out.p_ned_m, out.yaw_rad));
    const TimeNs now = io::monotonic_now_ns();
    const bool may_ask = now - last_mode_request_ns_ > 500 * kNsPerMs;
    if (out.request_offboard && t.custom_mode != kPx4ModeOffboard && !offboard_engaged_ && may_ask) {
      send(link_.set_mode_px4(kPx4ModeOffboard));
      last_mode_request_ns_ = now;
    }
    if (t.custom_mode == kPx4ModeOffboard) offboard_engaged_ = true;
    if (out.request_land) send(link_.command(mavlink::MAV_CMD_NAV_LAND, {0, 0, 0, NAN, NAN, NAN, NAN}));
    if (out.request_hold) send(link_.set_mode_px4(kPx4ModeLoiter));
  }

  // the calibration for a frame; nullopt while CAMERA_INFORMATION has not
  // come, or when the frame is not the size the calibration is for
  std::optional<CameraIntrinsics> intrinsics_for(const camera::FrameHeader& h) const {
    using From = CompanionOptions::IntrinsicsFrom;
    std::optional<CameraIntrinsics> k;
    int w = 0, ht = 0;
    if (o_.intrinsics_from == From::kFrames) {
      return CameraIntrinsics{h.intrinsics[0], h.intrinsics[1], h.intrinsics[2], h.intrinsics[3]};
    } else if (o_.intrinsics_from == From::kGiven) {
      k = o_.intrinsics;
      w = o_.intrinsics_width;
      ht = o_.intrinsics_height;
    } else {
      k = link_.camera_intrinsics();
      w = link_.camera_width();
      ht = link_.camera_height();
    }
    if (k && w > 0 && (static_cast<int>(h.width) != w || static_cast<int>(h.height) != ht)) {
      if (!size_mismatch_said_)
        say("the frames are %ux%u but the calibration is for %dx%d: frames not used", h.width, h.height, w, ht);
      size_mismatch_said_ = true;
      return std::nullopt;
    }
    return k;
  }

  void second() {
    if (link_.telemetry().heard) send(link_.heartbeat());
    if (o_.intrinsics_from == CompanionOptions::IntrinsicsFrom::kMavlink && link_.telemetry().heard) {
      if (!link_.camera_intrinsics()) {
        send(link_.request_camera_information(o_.camera_component));
        if (++calibration_requests_ % 5 == 0)
          say("no CAMERA_INFORMATION from component %u yet (%d requests)", o_.camera_component, calibration_requests_);
      } else if (!calibration_said_) {
        const CameraIntrinsics& k = *link_.camera_intrinsics();
        say("calibration from CAMERA_INFORMATION of component %u: fx %.2f fy %.2f cx %.1f cy %.1f px (%ux%u)",
            o_.camera_component, k.fx, k.fy, k.cx, k.cy, link_.camera_width(), link_.camera_height());
        calibration_said_ = true;
      }
    }
    const double wall_s = static_cast<double>(io::monotonic_now_ns() - t0_ns_) * 1e-9;
    if (o_.duration_s > 0 && wall_s >= o_.duration_s) done_ = true;
    if (!source_.open() && static_cast<long>(wall_s) % 5 == 0) say("waiting for camera %s", source_.spec().c_str());
  }

  void summary() {
    const double rate = processed_ > 0 ? 100.0 * static_cast<double>(detected_) / static_cast<double>(processed_) : 0;
    std::printf(
        "companion: %llu frames, %llu processed (%llu skipped busy, %llu by the rate cap, %llu without calibration), "
        "pad seen in %.1f %%, "
        "%llu LANDING_TARGET sent; detection %.2f ms mean / %.2f ms max; L_image %.2f ms mean / %.2f ms max; "
        "guidance phase %s\n",
        static_cast<unsigned long long>(frames_), static_cast<unsigned long long>(processed_),
        static_cast<unsigned long long>(busy_skipped_), static_cast<unsigned long long>(rate_skipped_),
        static_cast<unsigned long long>(uncalibrated_), rate, static_cast<unsigned long long>(targets_sent_),
        detect_stats_.mean(), detect_stats_.max(), l_image_ms_.mean(), l_image_ms_.max(), to_string(guidance_.phase()));
    std::fflush(stdout);
  }

  const CompanionOptions& o_;
  io::Reactor reactor_;
  std::unique_ptr<router::MavlinkEndpoint> vehicle_;  // the vehicle's MAVLink stream
  FrameSource source_;
  PadDetector detector_;
  LandingGuidance guidance_;
  VehicleLink link_;
  std::FILE* log_ = nullptr;
  TimeNs t0_ns_ = 0;
  camera::FrameHeader header_;
  std::vector<std::uint8_t> pixels_, scratch_;
  PadDetection detection_;
  bool pending_ = false;
  TimeNs release_ns_ = 0;
  double detect_ms_ = 0, last_l_image_ms_ = 0, next_process_s_ = 0;
  RunningStats detect_stats_, l_image_ms_;
  std::uint64_t frames_ = 0, processed_ = 0, detected_ = 0, busy_skipped_ = 0, rate_skipped_ = 0, targets_sent_ = 0,
                uncalibrated_ = 0;
  int calibration_requests_ = 0;
  bool calibration_said_ = false;
  mutable bool size_mismatch_said_ = false;  // said once, from wherever it was found
  bool first_seen_ = false, was_armed_ = false, landed_reported_ = false, done_ = false, offboard_engaged_ = false;
  int snapshot_k_ = 0;
  double next_snapshot_height_ = 1e9;
  TimeNs last_mode_request_ns_ = 0;
  static constexpr double kTrackingDepthM = 5.0;
  bool have_fix_ = false;
  double last_fix_s_ = 0;
  Vec3 last_fix_ned_m_ = Vec3::Zero();
};

}  // namespace

const char* companion_usage() {
  return "usage: hilsim-companion [-i N] [--camera shm:/NAME|udp:HOST:PORT] [--mavlink SPEC]\n"
         "                        [--guidance landing-target|offboard] [--pad-radius M] [--gimbal R,P,Y | --mount "
         "R,P,Y]\n"
         "                        [--camera-frd X,Y,Z] [--intrinsics K] [--rate-hz R] [--cpu-cap F]\n"
         "                        [--pair capture|latest] [--log FILE.csv] [--snapshots DIR] [--duration S]\n"
         "                        [--exit-when-landed] [--quiet]\n"
         "  -i N                 vehicle instance (default 0)\n"
         "  --camera SPEC        frames (default shm:/hilsim-x500_N-down)\n"
         "  --mavlink SPEC       the autopilot's onboard link (default udp-server:127.0.0.1:14540+N)\n"
         "  --guidance G         landing-target: LANDING_TARGET for the autopilot's precision landing (default);\n"
         "                       offboard: the companion flies the descent with position setpoints\n"
         "  --pad-radius M       the pad's outer radius (default 1.0)\n"
         "  --gimbal R,P,Y       a stabilized gimbal's angles, deg, yaw relative to the heading (default 0,-90,0)\n"
         "  --mount R,P,Y        a fixed mount instead, deg in the body frame\n"
         "  --camera-frd X,Y,Z   camera position in the body frame (default 0,0,0.1)\n"
         "  --intrinsics K       the camera's calibration: frames (what the frames carry, default),\n"
         "                       FX,FY,CX,CY in pixels, a ROS camera_info YAML file, or mavlink[:COMPID]:\n"
         "                       the CAMERA_INFORMATION of camera component COMPID (default 100)\n"
         "  --rate-hz R          process at most R frames per second of frame time\n"
         "  --cpu-cap F          behave as a computer F times as fast as this one (0 < F <= 1)\n"
         "  --pair P             capture: a frame meets the estimate of its capture time (default);\n"
         "                       latest: the newest estimate when the result is ready (naive)\n"
         "  --log FILE.csv       a row per processed frame; --snapshots DIR: annotated frames as PNG\n"
         "  --exit-when-landed   stop once the vehicle has landed and disarmed\n";
}

CameraIntrinsics read_camera_info(const std::string& path, int* width, int* height) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::invalid_argument("--intrinsics: cannot read '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("--intrinsics: " + path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  auto where = [&](const char* key) { return "--intrinsics: " + path + ": " + key; };
  auto number_list = [&](const char* key, std::size_t n) {
    const YAML::Node data = root[key] ? root[key]["data"] : YAML::Node();
    if (!data || !data.IsSequence() || data.size() != n)
      throw std::invalid_argument(where(key) + ".data: expected " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (const YAML::Node& x : data) {
      try {
        v.push_back(x.as<double>());
      } catch (const YAML::Exception&) {
        throw std::invalid_argument(where(key) + ".data: '" + x.Scalar() + "' is not a number");
      }
    }
    return v;
  };
  auto size = [&](const char* key) {
    try {
      const int v = root[key].as<int>();
      if (v > 0) return v;
    } catch (const YAML::Exception&) {}
    throw std::invalid_argument(where(key) + ": expected a positive image size");
  };
  *width = size("image_width");
  *height = size("image_height");
  const std::vector<double> m = number_list("camera_matrix", 9);
  if (!(m[0] > 0 && m[4] > 0) || m[1] != 0 || m[3] != 0 || m[6] != 0 || m[7] != 0 || m[8] != 1)
    throw std::invalid_argument(where("camera_matrix") + ": expected [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0");
  if (root["distortion_coefficients"]) {
    const YAML::Node d = root["distortion_coefficients"]["data"];
    for (const YAML::Node& x : d) {
      if (x.as<double>() != 0.0)
        throw std::invalid_argument(where("distortion_coefficients") +
                                    ": not zero; the pad detector expects a pinhole image");
    }
  }
  return CameraIntrinsics{m[0], m[4], m[2], m[5]};
}

CompanionOptions parse_companion_options(int argc, char** argv) {
  CompanionOptions o;
  bool gimbal = false, mount = false;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": needs a value");
      return argv[++i];
    };
    if (a == "-i") {
      o.instance = static_cast<int>(parse_number(a, value(), 0, 250));
    } else if (a == "--camera") {
      o.camera = value();
    } else if (a == "--mavlink") {
      o.mavlink = value();
    } else if (a == "--guidance") {
      const std::string g = value();
      if (g == "landing-target") {
        o.guidance.method = GuidanceMethod::kLandingTarget;
      } else if (g == "offboard") {
        o.guidance.method = GuidanceMethod::kOffboard;
      } else {
        throw std::invalid_argument("--guidance: expected landing-target or offboard, got '" + g + "'");
      }
    } else if (a == "--pad-radius") {
      o.pad_radius_m = parse_number(a, value(), 0.01, 100);
    } else if (a == "--gimbal" || a == "--mount") {
      const std::vector<double> v = parse_list(a, value(), 3);
      o.mount.rpy_deg = Vec3(v[0], v[1], v[2]);
      o.mount.stabilized = a == "--gimbal";
      (a == "--gimbal" ? gimbal : mount) = true;
    } else if (a == "--camera-frd") {
      const std::vector<double> v = parse_list(a, value(), 3);
      o.mount.position_frd_m = Vec3(v[0], v[1], v[2]);
    } else if (a == "--intrinsics") {
      const std::string v = value();
      if (v == "frames") {
        o.intrinsics_from = CompanionOptions::IntrinsicsFrom::kFrames;
      } else if (v == "mavlink" || v.rfind("mavlink:", 0) == 0) {
        o.intrinsics_from = CompanionOptions::IntrinsicsFrom::kMavlink;
        if (v.size() > 8) o.camera_component = static_cast<std::uint8_t>(parse_number(a, v.substr(8), 1, 255));
      } else if (v.find(',') != std::string::npos) {
        const std::vector<double> k = parse_list(a, v, 4);
        if (!(k[0] > 0 && k[1] > 0)) throw std::invalid_argument("--intrinsics: focal lengths must be positive");
        o.intrinsics = {k[0], k[1], k[2], k[3]};
        o.intrinsics_width = o.intrinsics_height = 0;
        o.intrinsics_from = CompanionOptions::IntrinsicsFrom::kGiven;
      } else {
        o.intrinsics = read_camera_info(v, &o.intrinsics_width, &o.intrinsics_height);
        o.intrinsics_from = CompanionOptions::IntrinsicsFrom::kGiven;
      }
    } else if (a == "--rate-hz") {
      o.max_rate_hz = parse_number(a, value(), 0.1, 1000);
    } else if (a == "--cpu-cap") {
      o.cpu_cap = parse_number(a, value(), 0.001, 1.0);
    } else if (a == "--pair") {
      const std::string p = value();
      if (p != "capture" && p != "latest")
        throw std::invalid_argument("--pair: expected capture or latest, got '" + p + "'");
      o.pair_at_capture = p == "capture";
    } else if (a == "--min-confidence") {
      o.min_confidence = parse_number(a, value(), 0, 1);
    } else if (a == "--log") {
      o.log_path = value();
    } else if (a == "--snapshots") {
      o.snapshot_dir = value();
    } else if (a == "--duration") {
      o.duration_s = parse_number(a, value(), 0, 1e6);
    } else if (a == "--exit-when-landed") {
      o.exit_when_landed = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else {
      throw std::invalid_argument("unknown option '" + a + "'");
    }
  }
  if (gimbal && mount) throw std::invalid_argument("--gimbal and --mount: give one of them");
  if (o.mavlink.empty()) o.mavlink = "udp-server:127.0.0.1:" + std::to_string(14540 + o.instance);
  if (o.camera.empty()) o.camera = "shm:/hilsim-x500_" + std::to_string(o.instance) + "-down";
  return o;
}

int run_companion(const CompanionOptions& options) {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  Companion c(options);
  return c.run();
}

}  // namespace hilsim::companion
