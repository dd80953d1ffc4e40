#pragma once
// hilsim-companion's program: a companion computer as a user would write
// one for the paper's case study. It reads its camera's frames (camera
// client library: shared memory, or UDP from another machine), finds the pad
// (PadDetector), turns it into a position in the autopilot's local frame
// with the autopilot's own estimate (target_geometry.h, VehicleLink) and
// guides the vehicle onto it (LandingGuidance): LANDING_TARGET for the
// autopilot's precision landing, or offboard setpoints. It knows nothing of
// the simulation but the frames' pixels, their capture time and the camera's
// calibration.
//
// Threads: one (a Reactor: the MAVLink socket, a frame poll, timers).
// `cpu_cap` (0, 1] makes it behave as a slower computer: each frame's
// result is released after processing_time / cpu_cap, and frames that come
// while it is busy are skipped — the paper's "board too slow" experiment.
//
// Outputs: a log line per event, a CSV row per processed frame (--log), a
// few annotated frames as PNG (--snapshots), and a summary at exit.

#include <cstdint>
#include <string>

#include "companion/landing_guidance.h"
#include "companion/target_geometry.h"

namespace hilsim::companion {

struct CompanionOptions {
  int instance = 0;
  std::string mavlink;  // default udp-server:127.0.0.1:14540+N (the autopilot's onboard link)
  std::string camera;  // shm:/NAME or udp:HOST:PORT; default shm:/hilsim-x500_N-down
  GuidanceConfig guidance;
  double pad_radius_m = 1.0;
  CameraMount mount;
  // where the camera's calibration comes from: the frames' header (as a
  // camera driver gives it, default), --intrinsics FX,FY,CX,CY or a ROS
  // camera_info YAML file (kGiven), or the camera's CAMERA_INFORMATION over
  // MAVLink (kMavlink, component `camera_component` of the vehicle)
  enum class IntrinsicsFrom { kFrames, kGiven, kMavlink };
  IntrinsicsFrom intrinsics_from = IntrinsicsFrom::kFrames;
  CameraIntrinsics intrinsics;  // kGiven
  int intrinsics_width = 0, intrinsics_height = 0;  // kGiven from a file: the image size it is for
  std::uint8_t camera_component = 100;  // kMavlink
  double max_rate_hz = 0;  // process at most this many frames per second (0: every frame)
  double cpu_cap = 1.0;
  double min_confidence = 0.5;
  // pair each frame with the estimate at its capture time (default), or with
  // the newest one when its result is ready — what a naive companion does;
  // with a slow computer the difference is the processing delay
  bool pair_at_capture = true;
  std::string log_path;
  std::string snapshot_dir;
  int snapshots = 6;
  double duration_s = 0;  // wall seconds, 0: until stopped or landed
  bool exit_when_landed = false;
  bool quiet = false;
};

// a ROS camera_info YAML file (camera_calibration's output: image_width,
// image_height, camera_matrix.data, distortion_coefficients.data): the
// pinhole it gives and its image size; throws std::invalid_argument naming
// the file and key. Distortion must be zero: the detector expects a pinhole image.
CameraIntrinsics read_camera_info(const std::string& path, int* width, int* height);

// parses argv (after the program name); throws std::invalid_argument naming the bad option
CompanionOptions parse_companion_options(int argc, char** argv);
const char* companion_usage();

// runs until stopped (SIGINT/SIGTERM), the duration, or landing; returns the exit code
int run_companion(const CompanionOptions& options);

}  // namespace hilsim::companion
