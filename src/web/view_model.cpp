#include "web/view_model.h"

#include "web/json_text.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/time.h"
#include "io/clock.h"
#include "math/rotation.h"
#include "sim/collision_shape.h"

namespace hilsim::web {
namespace {

using json = nlohmann::json;

// FRD <-> FLU body axes (a half turn about x; NED <-> ENU is world::enu_from_ned)
const Mat3& frd_from_flu() {
  static const Mat3 r = Vec3(1, -1, -1).asDiagonal().toDenseMatrix();
  return r;
}

// rounded to a decimal step; dividing (not multiplying by the step) gives the
// double nearest the decimal, so the JSON carries "0.7071", not "0.7071000000000001"
double round_to(double v, double step) {
  const double inv = std::round(1.0 / step);
  return std::round(v * inv) / inv;
}

json vec(const Vec3& v, double step = 1e-3) {
  return json::array({round_to(v.x(), step), round_to(v.y(), step), round_to(v.z(), step)});
}
json quat(const Quat& q) {
  const Quat n = q.normalized();
  return json::array({round_to(n.w(), 1e-4), round_to(n.x(), 1e-4), round_to(n.y(), 1e-4), round_to(n.z(), 1e-4)});
}
template <typename A>
json array_of(const A& a, double step) {
  json j = json::array();
  for (double v : a) j.push_back(round_to(v, step));
  return j;
}

// a body's pose as the page draws it: ENU position, world-from-FLU-body rotation
Quat enu_flu_from_ned_frd(const Quat& q_ned_frd) {
  return Quat(world::enu_rotation_from_ned(q_ned_frd.normalized().toRotationMatrix()) * frd_from_flu());
}

json vehicle_shape(const std::string& model) {
  json geoms = json::array();
  sim::CollisionShape shape;
  try {
    shape = sim::load_collision_shape(model);
  } catch (const std::exception&) {
    return geoms;  // a C plug-in model without a preset: the page draws a marker
  }
  for (std::size_t i = 0; i < shape.geoms.size(); ++i) {
    const sim::CollisionGeom& g = shape.geoms[i];
    json j;
    j["type"] = sim::collision_geom_type_name(g.type);
    j["size"] = vec(g.size_m, 1e-4);
    j["pos"] = vec(frd_from_flu() * g.position_frd_m, 1e-4);  // the same half turn maps FRD to FLU
    j["quat"] = quat(Quat(frd_from_flu() * g.q_body_geom.toRotationMatrix()));
    j["rotor"] = i < shape.rotor_of_geom.size() ? shape.rotor_of_geom[i] : -1;
    j["label"] = g.label;
    geoms.push_back(j);
  }
  return geoms;
}

}  // namespace

ViewModel::ViewModel(runtime::FrameworkCore& core) : core_(core) {
  const runtime::Scenario& sc = core.scenario();
  json scene;
  scene["scenario"] = sc.name;
  scene["file"] = sc.file;
  scene["sync"] = runtime::to_string(sc.sync);
  scene["sim_rate_hz"] = sc.sim_rate_hz;
  scene["frame"] = "ENU (x east, y north, z up); bodies FLU";
  json geoms = json::array();
  if (const world::World* w = core.world()) {
    scene_ = world::describe(*w);
    scene["world_file"] = w->config().file;
    scene["lighting"] = w->config().lighting;
    for (const world::SceneGeom& g : scene_.geoms) {
      json j;
      j["name"] = g.name;
      j["type"] = world::to_string(g.type);
      j["size"] = array_of(g.size, 1e-4);
      j["pos"] = array_of(g.pos, 1e-4);
      j["quat"] = array_of(g.quat, 1e-5);
      j["rgba"] = array_of(g.rgba, 1e-3);
      if (g.texture >= 0) {
        j["texture"] = g.texture;
        j["texrepeat"] = array_of(g.texrepeat, 1e-3);
        j["texuniform"] = g.texuniform;
      }
      if (g.object >= 0) j["object"] = g.object;
      if (g.mesh >= 0) j["mesh"] = g.mesh;
      if (g.hfield >= 0) j["hfield"] = g.hfield;
      j["collides"] = g.collides;
      geoms.push_back(j);
    }
    json meshes = json::array();
    for (const world::SceneMesh& m : scene_.meshes)
      meshes.push_back({{"vertices", array_of(m.vertices, 1e-4)}, {"faces", m.faces}});
    scene["meshes"] = meshes;
    json hfields = json::array();
    for (const world::SceneHfield& h : scene_.hfields)
      hfields.push_back({{"nrow", h.nrow},
                         {"ncol", h.ncol},
                         {"size", array_of(h.size, 1e-4)},
                         {"heights", array_of(h.heights, 1e-4)}});
    scene["hfields"] = hfields;
    json textures = json::array();
    for (std::size_t i = 0; i < scene_.textures.size(); ++i)
      textures.push_back({{"url", "/api/texture/" + std::to_string(i) + ".png"},
                          {"width", scene_.textures[i].width},
                          {"height", scene_.textures[i].height}});
    scene["textures"] = textures;
    json objects = json::array();
    for (std::size_t i = 0; i < w->object_count(); ++i) {
      const world::ObjectSpec& o = w->object(i);
      objects.push_back({{"index", i},
                         {"name", o.name},
                         {"driven", o.driven},
                         {"moving", o.motion.type != world::ObjectMotion::Type::kNone}});
    }
    scene["objects"] = objects;
  } else {
    // no world: the flat ground hilsim flies on
    scene["lighting"] = "as-is";
    geoms.push_back({{"name", "ground"},
                     {"type", "plane"},
                     {"size", {500, 500, 0.1}},
                     {"pos", {0, 0, 0}},
                     {"quat", {1, 0, 0, 0}},
                     {"rgba", {0.55, 0.6, 0.5, 1}},
                     {"collides", true}});
    scene["objects"] = json::array();
    scene["meshes"] = json::array();
    scene["hfields"] = json::array();
    scene["textures"] = json::array();
  }
  scene["geoms"] = geoms;
  json vehicles = json::array();
  for (const auto& s : core.sessions()) {
    const runtime::VehicleConfig& c = s->config();
    json cams = json::array();
    for (const render::CameraConfig& cam : c.cameras) {
      // optical axis: body x turned by the mount (FRD), or by the gimbal in the level frame
      const Vec3 rpy = (cam.stabilized ? cam.gimbal_rpy_deg : cam.rpy_deg) * kDegToRad;
      const Vec3 axis_frd = quat_from_euler({rpy.x(), rpy.y(), rpy.z()}) * Vec3::UnitX();
      cams.push_back({{"name", cam.name},
                      {"pos_flu", vec(frd_from_flu() * cam.position_frd_m, 1e-4)},
                      {"axis_flu", vec(frd_from_flu() * axis_frd, 1e-4)},
                      {"stabilized", cam.stabilized},
                      {"width", cam.width},
                      {"height", cam.height},
                      {"rate_hz", cam.rate_hz},
                      {"url", "/api/camera/" + c.name + "/" + cam.name + ".jpg"}});
    }
    vehicles.push_back({{"name", c.name},
                        {"sysid", c.sysid},
                        {"model", c.model},
                        {"link", runtime::to_string(c.link.kind)},
                        {"sync", runtime::to_string(s->sync())},
                        {"shape", vehicle_shape(c.model)},
                        {"cameras", cams}});
  }
  scene["vehicles"] = vehicles;
  scene_json_ = json_text(scene);
  const std::size_t n = core.sessions().size();
  last_sim_us_.assign(n, 0);
  last_wall_s_.assign(n, 0);
  rtf_.assign(n, 0);
}

std::string ViewModel::texture_png(std::size_t i) const {
  if (i >= scene_.textures.size()) return {};
  const world::SceneTexture& t = scene_.textures[i];
  cv::Mat rgb(t.height, t.width, CV_8UC3, const_cast<std::uint8_t*>(t.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> png;
  cv::imencode(".png", bgr, png);
  return std::string(png.begin(), png.end());
}

std::string ViewModel::state_json() {
  const double wall_s = core_.elapsed_s();
  json vehicles = json::array();
  runtime::TelemetryBoard& board = core_.telemetry();
  std::uint64_t t_us = 0;
  bool paused = false;
  for (std::size_t i = 0; i < core_.sessions().size(); ++i) {
    const runtime::VehicleSession& s = *core_.sessions()[i];
    const runtime::ViewSample v = s.view();
    const runtime::VehicleTelemetry tel = board.read(i);
    t_us = std::max(t_us, v.sim_time_us);
    paused = paused || v.paused;
    // real-time factor over at least 0.5 s of wall time
    if (wall_s - last_wall_s_[i] >= 0.5) {
      if (last_wall_s_[i] > 0 && v.sim_time_us >= last_sim_us_[i])
        rtf_[i] = static_cast<double>(v.sim_time_us - last_sim_us_[i]) * 1e-6 / (wall_s - last_wall_s_[i]);
      last_wall_s_[i] = wall_s;
      last_sim_us_[i] = v.sim_time_us;
    }
    const Vec3 p_ned(v.p_ned_m[0], v.p_ned_m[1], v.p_ned_m[2]);
    const Vec3 v_ned(v.v_ned_m_s[0], v.v_ned_m_s[1], v.v_ned_m_s[2]);
    const Quat q(v.q_ned_body[0], v.q_ned_body[1], v.q_ned_body[2], v.q_ned_body[3]);
    json motors = json::array();
    const int n_motors = std::min(8, s.vehicle().model().actuator_count());
    for (int k = 0; k < n_motors; ++k) motors.push_back(round_to(v.motors[k], 1e-3));
    json j = {
        {"name", s.name()},
        {"sim_s", round_to(static_cast<double>(v.sim_time_us) * 1e-6, 1e-3)},
        {"p", vec(world::enu_from_ned(p_ned))},
        {"q", quat(enu_flu_from_ned_frd(q))},
        {"v", vec(world::enu_from_ned(v_ned), 1e-2)},
        {"motors", motors},
        {"link", runtime::to_string(static_cast<runtime::LinkState>(v.link_state))},
        {"actuators_armed", v.armed},
        {"impacts", v.impacts},
        {"l_sim_us", v.l_sim_ns < 0 ? json(nullptr) : json(round_to(static_cast<double>(v.l_sim_ns) * 1e-3, 0.1))},
        {"t_sns_us", v.t_sns_ns < 0 ? json(nullptr) : json(round_to(static_cast<double>(v.t_sns_ns) * 1e-3, 0.1))},
        {"rtf", round_to(rtf_[i], 1e-3)}};
    if (v.paused) j["paused"] = true;
    // faults only while one is active (the message stays small for fleets)
    const runtime::SessionControl& c = s.control();
    const bool cut = c.link_cut_until_ns.load() > io::monotonic_now_ns();
    if (c.gps_lost.load() || c.failed_motors.load() != 0 || c.noise_scale.load() != 1.0f || cut)
      j["faults"] = {{"gps_lost", c.gps_lost.load()},
                     {"failed_motors", c.failed_motors.load()},
                     {"noise_scale", c.noise_scale.load()},
                     {"link_cut", cut}};
    if (tel.heartbeats > 0) {
      j["telemetry"] = {{"armed", tel.armed},
                        {"mode", std::string(tel.mode.data())},
                        {"heartbeat_age_s", round_to(ns_to_s(io::monotonic_now_ns() - tel.last_heartbeat_ns), 1e-2)},
                        {"battery_pct", tel.battery_remaining_pct},
                        {"battery_v", round_to(tel.battery_v, 1e-2)},
                        {"gps_fix", tel.gps_fix},
                        {"satellites", tel.satellites},
                        {"last_text", std::string(tel.last_text.data())}};
    }
    vehicles.push_back(j);
  }
  json objects = json::array();
  if (const world::World* w = core_.world()) {
    const TimeNs t_ns = static_cast<TimeNs>(t_us) * kNsPerUs;
    for (std::size_t i = 0; i < w->object_count(); ++i) {
      const world::PoseStamp p = w->object_pose(i, t_ns);
      // an object's MuJoCo body frame is FLU (world.cpp: ned_to_enu * R * flu_to_frd)
      objects.push_back(
          {{"index", i}, {"p", vec(world::enu_from_ned(p.p_ned_m))}, {"q", quat(enu_flu_from_ned_frd(p.q_ned_body))}});
    }
  }
  runtime::StatusTextEntry e;
  while (board.pop_text(e)) {
    TextRecord r;
    r.seq = ++text_count_;
    r.sysid = e.sysid;
    r.severity = e.severity;
    r.wall_s = wall_s;
    r.text = e.text.data();
    texts_.push_back(std::move(r));
  }
  if (texts_.size() > 200) texts_.erase(texts_.begin(), texts_.begin() + static_cast<long>(texts_.size() - 200));
  // the newest 20 with their numbers: a page shows each once, whichever message it came in
  json texts = json::array();
  for (std::size_t i = texts_.size() > 20 ? texts_.size() - 20 : 0; i < texts_.size(); ++i) {
    const TextRecord& r = texts_[i];
    texts.push_back({{"seq", r.seq},
                     {"sysid", r.sysid},
                     {"severity", r.severity},
                     {"wall_s", round_to(r.wall_s, 1e-2)},
                     {"text", r.text}});
  }
  json state = {{"type", "state"},
                {"wall_s", round_to(wall_s, 1e-3)},
                {"sim_s", round_to(static_cast<double>(t_us) * 1e-6, 1e-3)},
                {"paused", paused},
                {"speed", core_.sessions().empty() ? 0.0 : core_.sessions()[0]->control().speed.load()},
                {"vehicles", vehicles},
                {"objects", objects},
                {"texts", texts},
                {"text_count", text_count_}};
  return json_text(state);
}

}  // namespace hilsim::web
