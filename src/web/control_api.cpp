#include "web/control_api.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/config.h"
#include "io/clock.h"
#include "web/json_text.h"
#include "math/rotation.h"

namespace hilsim::web {
namespace {

using json = nlohmann::json;

// messages may quote what the client sent: json_text replaces bytes that are not UTF-8
ApiResponse ok(const std::string& message) { return {200, json_text(json{{"ok", true}, {"message", message}})}; }
ApiResponse fail(int status, const std::string& message) { return {status, json_text(json{{"error", message}})}; }

// a number field: absent -> fallback; present but not a finite number in [lo, hi] -> error
struct Field {
  bool present = false;
  double value = 0;
  std::string error;
};
Field number(const json& j, const char* key, double lo, double hi) {
  Field f;
  if (!j.contains(key)) return f;
  f.present = true;
  const json& v = j.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo || v.get<double>() > hi) {
    f.error = std::string("'") + key + "' must be a number in [" + json(lo).dump() + ", " + json(hi).dump() + "]";
    return f;
  }
  f.value = v.get<double>();
  return f;
}

}  // namespace

ControlApi::ControlApi(runtime::FrameworkCore& core, bool readonly) : core_(core), readonly_(readonly) {
  if (const world::World* w = core.world()) drives_.resize(w->object_count());
}

ApiResponse ControlApi::post(const std::string& target, const std::string& body) {
  if (readonly_) return fail(403, "read-only: this view was started with --web-readonly");
  json j;
  try {
    j = json::parse(body);
  } catch (const json::exception& e) {  // not JSON, or a number no double holds (out_of_range)
    return fail(400, std::string("the body is not JSON: ") + e.what());
  }
  if (!j.is_object()) return fail(400, "the body must be a JSON object");
  auto& sessions = core_.sessions();

  if (target == "/api/sim") {
    if (!j.contains("action") || !j["action"].is_string())
      return fail(400, "'action' missing: pause, resume, step or speed");
    const std::string action = j["action"];
    if (action == "pause" || action == "step") {
      for (const auto& s : sessions)
        if (s->sync() != runtime::SyncMode::kLockstep)
          return fail(
              409, "cannot pause: vehicle '" + s->name() + "' is not in lockstep (its autopilot keeps its own clock)");
      const Field secs = number(j, "seconds", 0.0, 60.0);
      if (!secs.error.empty()) return fail(400, secs.error);
      for (const auto& s : sessions) {
        runtime::SessionControl& c = s->control();
        const std::uint64_t now_us = s->view().sim_time_us;
        if (action == "step") {
          const double step_s = secs.present ? secs.value : 0.1;
          const bool was_paused = c.paused.load();
          const std::uint64_t from = was_paused ? std::max(now_us, c.step_until_us.load()) : now_us;
          c.step_until_us.store(from + static_cast<std::uint64_t>(step_s * 1e6));
        } else {
          c.step_until_us.store(0);
        }
        c.paused.store(true);
      }
      return ok(action == "pause" ? "paused" : "stepping");
    }
    if (action == "resume") {
      for (const auto& s : sessions) s->control().paused.store(false);
      return ok("resumed");
    }
    if (action == "speed") {
      const Field v = number(j, "value", 0.0, 1000.0);
      if (!v.present) return fail(400, "'value' missing: the real-time factor cap (0: unlimited)");
      if (!v.error.empty()) return fail(400, v.error);
      for (const auto& s : sessions) s->control().speed.store(v.value);
      return ok(v.value > 0 ? "speed cap " + json(v.value).dump() + "x" : "speed unlimited");
    }
    return fail(400, "unknown action '" + action + "': pause, resume, step or speed");
  }

  if (target == "/api/fault") {
    if (!j.contains("vehicle")) return fail(400, "'vehicle' missing: a vehicle's name or index");
    runtime::VehicleSession* s = nullptr;
    const json& v = j["vehicle"];
    if (v.is_number_integer()) {
      const long i = v.get<long>();
      if (i < 0 || i >= static_cast<long>(sessions.size()))
        return fail(404,
                    "no vehicle " + std::to_string(i) + " (" + std::to_string(sessions.size()) + " in the scenario)");
      s = sessions[static_cast<std::size_t>(i)].get();
    } else if (v.is_string()) {
      s = core_.session(v.get<std::string>());
      if (!s) return fail(404, "no vehicle named '" + v.get<std::string>() + "'");
    } else {
      return fail(400, "'vehicle' must be a name or an index");
    }
    if (!j.contains("fault") || !j["fault"].is_string())
      return fail(400, "'fault' missing: gps_loss, motor_failure, wind_gust, sensor_noise, link_cut or clear");
    const std::string fault = j["fault"];
    runtime::SessionControl& c = s->control();
    const bool on = !j.contains("on") || (j["on"].is_boolean() && j["on"].get<bool>());
    if (j.contains("on") && !j["on"].is_boolean()) return fail(400, "'on' must be true or false");
    if (fault == "gps_loss") {
      c.gps_lost.store(on);
      return ok(s->name() + ": GPS " + (on ? "lost" : "back"));
    }
    if (fault == "motor_failure") {
      const int count = s->vehicle().model().actuator_count();
      const Field m = number(j, "motor", 1, 32);
      if (!m.present) return fail(400, "'motor' missing: 1.." + std::to_string(count));
      if (!m.error.empty()) return fail(400, m.error);
      const int motor = static_cast<int>(m.value);
      if (motor != m.value || motor > count)
        return fail(409, s->name() + " has motors 1.." + std::to_string(count) + ", not " + json(m.value).dump());
      const std::uint32_t bit = 1u << (motor - 1);
      if (on)
        c.failed_motors.fetch_or(bit);
      else
        c.failed_motors.fetch_and(~bit);
      return ok(s->name() + ": motor " + std::to_string(motor) + (on ? " failed" : " restored"));
    }
    if (fault == "wind_gust") {
      const Field speed = number(j, "speed_m_s", 0, 60);
      const Field dir = number(j, "direction_deg", -360, 360);
      const Field dur = number(j, "duration_s", 0.1, 60);
      for (const Field* f : {&speed, &dir, &dur})
        if (!f->error.empty()) return fail(400, f->error);
      const double a = speed.present ? speed.value : 8.0;
      // the direction the gust blows towards, clockwise from north
      const double psi = (dir.present ? dir.value : 90.0) * kDegToRad;
      const double d = dur.present ? dur.value : 3.0;
      c.request_gust(static_cast<float>(a * std::cos(psi)), static_cast<float>(a * std::sin(psi)), 0.0f,
                     static_cast<float>(d));
      return ok(s->name() + ": gust " + json(a).dump() + " m/s for " + json(d).dump() + " s");
    }
    if (fault == "sensor_noise") {
      const Field k = number(j, "scale", 0, 1000);
      if (!k.error.empty()) return fail(400, k.error);
      const double scale = k.present ? k.value : (on ? 10.0 : 1.0);
      c.noise_scale.store(static_cast<float>(scale));
      return ok(s->name() + ": sensor noise x" + json(scale).dump());
    }
    if (fault == "link_cut") {
      const Field secs = number(j, "seconds", 0, 600);
      if (!secs.error.empty()) return fail(400, secs.error);
      const double t = secs.present ? secs.value : 3.0;
      c.link_cut_until_ns.store(on ? io::monotonic_now_ns() + s_to_ns(t) : 0);
      return ok(s->name() + (on ? ": link cut for " + json(t).dump() + " s" : ": link restored"));
    }
    if (fault == "clear") {
      c.gps_lost.store(false);
      c.failed_motors.store(0);
      c.noise_scale.store(1.0f);
      c.link_cut_until_ns.store(0);
      c.clear_faults_seq.fetch_add(1, std::memory_order_release);
      return ok(s->name() + ": faults cleared");
    }
    // every other kind as a scenario's `faults:` entry says it (JSON is YAML),
    // on the session's sim clock: from now (or `at`) for `for` seconds
    json entry = j;
    entry.erase("on");
    runtime::FaultSpec spec;
    try {
      const ConfigNode node = ConfigNode::load_string(json_text(entry), "request");
      spec = runtime::parse_fault(node, false, -1.0, s->vehicle().model().actuator_count());
    } catch (const ConfigError& e) {
      return fail(400, std::string(e.what()) + " (faults: gps_loss, motor_failure, wind_gust, sensor_noise, " +
                           "link_cut, clear and " + runtime::fault_kind_names() + ")");
    }
    if (!c.fault_requests.push(spec)) return fail(503, s->name() + ": too many fault requests waiting; try again");
    return ok(s->name() + ": " + runtime::to_string(spec.kind) +
              (spec.duration_s > 0 ? " for " + json(spec.duration_s).dump() + " s" : " until cleared"));
  }

  if (target == "/api/drive") {
    world::World* w = core_.mutable_world();
    if (!w) return fail(409, "this scenario has no world: nothing to drive");
    if (!j.contains("object")) return fail(400, "'object' missing: a driven object's name or index");
    int index = -1;
    if (j["object"].is_number_integer())
      index = j["object"].get<int>();
    else if (j["object"].is_string())
      index = w->object_index(j["object"].get<std::string>());
    else
      return fail(400, "'object' must be a name or an index");
    if (index < 0 || index >= static_cast<int>(w->object_count()))
      return fail(404, "no such object: " + j["object"].dump());
    const world::ObjectSpec& spec = w->object(static_cast<std::size_t>(index));
    if (!spec.driven) return fail(409, "object '" + spec.name + "' is not driven (set driven: true in the scenario)");
    const Field vn = number(j, "v_north", -50, 50), ve = number(j, "v_east", -50, 50), vu = number(j, "v_up", -20, 20),
                yr = number(j, "yaw_rate_deg_s", -360, 360);
    for (const Field* f : {&vn, &ve, &vu, &yr})
      if (!f->error.empty()) return fail(400, f->error);
    Drive& d = drives_[static_cast<std::size_t>(index)];
    d.v_ned_m_s = Vec3(vn.value, ve.value, -vu.value);
    d.yaw_rate_rad_s = yr.value * kDegToRad;
    d.until_wall_s = core_.elapsed_s() + 0.5;
    return ok("driving '" + spec.name + "'");
  }
  return fail(404, "no such endpoint: POST " + target);
}

void ControlApi::tick(double wall_s) {
  world::World* w = core_.mutable_world();
  const double dt = last_tick_s_ < 0 ? 0 : std::min(0.1, wall_s - last_tick_s_);
  last_tick_s_ = wall_s;
  if (!w || dt <= 0) return;
  const TimeNs sim_ns =
      core_.sessions().empty() ? 0 : static_cast<TimeNs>(core_.sessions()[0]->view().sim_time_us) * kNsPerUs;
  for (std::size_t i = 0; i < drives_.size(); ++i) {
    Drive& d = drives_[i];
    if (!w->object(i).driven) continue;
    if (d.pose.sim_time_ns < 0) d.pose = w->object_pose(i, sim_ns);  // start from where it is
    const bool moving = wall_s < d.until_wall_s;
    d.pose.v_ned_m_s = moving ? d.v_ned_m_s : Vec3::Zero();
    d.pose.omega_body_rad_s = Vec3(0, 0, moving ? d.yaw_rate_rad_s : 0.0);
    if (!moving) continue;
    d.pose.p_ned_m += d.v_ned_m_s * dt;
    d.pose.q_ned_body =
        (Quat(Eigen::AngleAxisd(d.yaw_rate_rad_s * dt, Vec3::UnitZ())) * d.pose.q_ned_body).normalized();
    d.pose.sim_time_ns = sim_ns;
    w->drive_object(i, d.pose);
  }
}

}  // namespace hilsim::web
