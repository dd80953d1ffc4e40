#pragma once
// The control API (HTTP JSON, docs/web.md): what the page's buttons and keys
// do, and what a script can do with curl.
//
//   POST /api/sim    {"action": "pause" | "resume" | "step" [, "seconds": 0.1] | "speed", "value": X}
//   POST /api/fault  {"vehicle": NAME | INDEX, "fault": "gps_loss" | "motor_failure" | "wind_gust" |
//                     "sensor_noise" | "link_cut" | "clear", ...}
//                    or any other kind of a scenario's faults: list with its keys
//                    (runtime/fault_schedule.h), from now (or "at") for "for" seconds
//   POST /api/drive  {"object": NAME | INDEX, "v_north": m/s, "v_east": m/s, "v_up": m/s,
//                     "yaw_rate_deg_s": deg/s}   (held 0.5 s; send again to keep moving)
//
// Answers: 200 {"ok": true, "message": ...}; 400 {"error": ...} naming the
// field that is wrong; 403 when the view is read-only (--web-readonly); 404
// for an unknown vehicle or object; 409 when the command does not apply
// (pause without lockstep, a motor the model does not have, an object that
// is not driven).
//
// Thread safety: the web thread's own. Commands reach the sessions through
// their SessionControl atomics and the world's driven-object SeqLocks (this
// is their one writer).

#include <string>
#include <vector>

#include "runtime/core.h"

namespace hilsim::web {

struct ApiResponse {
  int status = 200;
  std::string body;  // JSON
};

class ControlApi {
 public:
  ControlApi(runtime::FrameworkCore& core, bool readonly);

  // `target`: /api/sim, /api/fault or /api/drive; `body`: the request's JSON
  ApiResponse post(const std::string& target, const std::string& body);
  // moves the driven objects by their commanded velocities (call at ~50 Hz)
  void tick(double wall_s);
  bool readonly() const { return readonly_; }

 private:
  struct Drive {
    Vec3 v_ned_m_s = Vec3::Zero();
    double yaw_rate_rad_s = 0;
    double until_wall_s = 0;
    world::PoseStamp pose;
  };
  runtime::FrameworkCore& core_;
  bool readonly_;
  std::vector<Drive> drives_;  // per world object
  double last_tick_s_ = -1;
};

}  // namespace hilsim::web
