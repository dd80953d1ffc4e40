#pragma once
// The companion's guidance onto the pad, the two ways the field uses:
//
//   kLandingTarget  the autopilot lands itself (PX4 precland with
//                   landing_target_estimator, the reference autopilot's
//                   precision landing); the companion only reports where the
//                   pad is: a LANDING_TARGET in MAV_FRAME_LOCAL_NED for every
//                   frame that sees it. Searching and fall-back are the
//                   autopilot's (PLD_SRCH_TOUT, PLD_BTOUT).
//   kOffboard       the paper's method (§6, Fig. 14): the companion flies the
//                   vehicle with SET_POSITION_TARGET_LOCAL_NED. It takes over
//                   when the mission has reached its last item (the approach
//                   point) and the vehicle has settled there, then
//                     kSearch   pad not seen: an expanding square at the
//                               takeover height, legs of search_leg_m;
//                     kAlign    hold the height, fly over the pad;
//                     kDescend  descend over the pad (faster when high),
//                               pausing while off by more than align_radius_m;
//                     kLand     below land_height_m: MAV_CMD_NAV_LAND, the
//                               autopilot lands and disarms;
//                     kHold     pad lost for lost_abort_s, or no pad within
//                               search_timeout_s: the autopilot's hold mode.
//                   A pad lost for lost_pause_s, or for 2.5 of its own
//                   measurement intervals if that is longer (a slow
//                   companion), stops the descent where it is.
//
// The pad position is filtered (mean of the last measurements, a jump of
// more than jump_reject_m from the filter rejected unless it persists).
// Units: SI, seconds of autopilot time. Thread safety: none.

#include <cstdint>
#include <optional>

#include "math/types.h"

namespace hilsim::companion {

enum class GuidanceMethod { kLandingTarget, kOffboard };
const char* to_string(GuidanceMethod m);

struct GuidanceConfig {
  GuidanceMethod method = GuidanceMethod::kLandingTarget;
  double settle_speed_m_s = 0.3;  // takeover once slower than this at the last item
  double align_radius_m = 0.25;
  double descent_fast_m_s = 1.0;  // above slow_height_m over the pad
  double descent_slow_m_s = 0.5;
  double slow_height_m = 4.0;
  double land_height_m = 0.7;  // hand over to the autopilot's landing below this
  double lost_pause_s = 0.5;
  double lost_abort_s = 8.0;
  double search_start_s = 2.0;  // after takeover without a pad
  double search_leg_m = 3.0;
  double search_timeout_s = 60.0;
  double jump_reject_m = 1.0;
};

class LandingGuidance {
 public:
  enum class Phase { kWait, kSearch, kAlign, kDescend, kLand, kHold, kDone };

  explicit LandingGuidance(const GuidanceConfig& config = {}) : config_(config) {}

  // a pad measurement (local NED) from a frame taken at t_s
  void on_pad(double t_s, const Vec3& pad_ned_m);

  struct Vehicle {
    double t_s = 0;
    Vec3 p_ned_m = Vec3::Zero(), v_ned_m_s = Vec3::Zero();
    double yaw_rad = 0;
    bool armed = false, in_air = false;
    bool at_last_item = false;  // mission at its last item (the approach point)
  };
  struct Output {
    bool setpoint = false;  // stream this position setpoint (offboard)
    Vec3 p_ned_m = Vec3::Zero();
    double yaw_rad = 0;
    bool request_offboard = false, request_land = false, request_hold = false;
    const char* event = nullptr;  // a phase change, for the log
  };
  // offboard: call at the setpoint rate (>= 10 Hz)
  Output update(const Vehicle& v);

  Phase phase() const { return phase_; }
  bool pad_known() const { return have_pad_; }
  const Vec3& pad_ned_m() const { return pad_ned_m_; }
  double last_pad_s() const { return last_pad_s_; }

 private:
  void enter(Phase p, double t_s, Output& out, const char* event);
  Vec3 search_point(double t_s) const;

  GuidanceConfig config_;
  Phase phase_ = Phase::kWait;
  double phase_since_s_ = 0;
  // pad filter
  static constexpr int kWindow = 8;
  Vec3 window_[kWindow];
  int n_window_ = 0, next_window_ = 0, rejected_in_row_ = 0;
  bool have_pad_ = false;
  Vec3 pad_ned_m_ = Vec3::Zero();
  double last_pad_s_ = -1e9;
  double interval_s_ = 0;  // smoothed time between measurements
  // setpoint state
  Vec3 takeover_ned_m_ = Vec3::Zero();
  double z_sp_ned_m_ = 0;
  double yaw_sp_rad_ = 0;
  double last_update_s_ = 0;
};

const char* to_string(LandingGuidance::Phase p);

}  // namespace hilsim::companion
