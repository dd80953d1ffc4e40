#include "world/world_config.h"

#include <cstdio>

#include <cmath>
#include <filesystem>
#include <set>

#include "common/data_dirs.h"

namespace hilsim::world {
namespace {

namespace fs = std::filesystem;

std::string resolve(const ConfigNode& node, const std::string& key, const std::string& base_dir, const char* what) {
  const std::string name = node.required(key).as<std::string>();
  if (name.empty()) node[key].fail(std::string("expected the path of ") + what);
  std::error_code ec;
  const fs::path p(name);
  if (p.is_absolute()) {
    if (!fs::is_regular_file(p, ec)) node[key].fail(std::string(what) + " '" + name + "' not found");
    return p.string();
  }
  const fs::path local = fs::path(base_dir) / p;
  if (!base_dir.empty() && fs::is_regular_file(local, ec)) return fs::absolute(local).string();
  const std::string shipped = find_data_file("worlds", name);
  if (!shipped.empty()) return fs::absolute(shipped).string();
  node[key].fail(std::string(what) + " '" + name + "' not found in " +
                 (base_dir.empty() ? std::string() : base_dir + ", ") + describe_data_dirs("worlds"));
}

ObjectMotion read_motion(const ConfigNode& m) {
  ObjectMotion out;
  if (!m.defined()) return out;
  m.expect_keys({"type", "waypoints_ned_m", "speed_m_s", "loop", "axis_ned", "amplitude_m", "amplitude_deg", "period_s",
                 "phase_s"});
  const std::string type = m.get_choice("type", "", {"path", "oscillate", "swing"});
  if (type.empty()) m.fail("missing required key 'type' (path, oscillate or swing)");
  out.period_s = m.get_double("period_s", out.period_s, 1e-3, 1e6);
  out.phase_s = m.get_double("phase_s", out.phase_s, -1e6, 1e6);
  if (type == "path") {
    out.type = ObjectMotion::Type::kPath;
    const ConfigNode wps = m.required("waypoints_ned_m");
    if (!wps.is_sequence() || wps.size() < 2) wps.fail("expected a list of at least 2 waypoints [n, e, d]");
    for (std::size_t i = 0; i < wps.size(); ++i) {
      const ConfigNode w = wps[i];
      if (!w.is_sequence() || w.size() != 3) w.fail("expected [north, east, down] in metres");
      out.waypoints_ned_m.emplace_back(w[0].as<double>(), w[1].as<double>(), w[2].as<double>());
      if (!out.waypoints_ned_m.back().allFinite()) w.fail("expected finite numbers");
    }
    out.speed_m_s = m.get_double("speed_m_s", out.speed_m_s, 1e-3, 1e3);
    out.loop = m.get_bool("loop", out.loop);
  } else if (type == "oscillate") {
    out.type = ObjectMotion::Type::kOscillate;
    out.axis_ned = config_vec3(m, "axis_ned", out.axis_ned);
    if (out.axis_ned.norm() < 1e-6) m["axis_ned"].fail("expected a non-zero axis");
    out.axis_ned.normalize();
    out.amplitude_m = m.get_double("amplitude_m", out.amplitude_m, 0.0, 1e4);
  } else {
    out.type = ObjectMotion::Type::kSwing;
    out.amplitude_deg = m.get_double("amplitude_deg", out.amplitude_deg, 0.0, 360.0);
  }
  return out;
}

ObjectSpec read_object(const ConfigNode& o, const std::string& base_dir) {
  o.expect_keys({"name", "shape", "size_m", "radius_m", "height_m", "mesh", "scale", "position_ned_m", "rpy_deg",
                 "rgba", "tag", "collide", "driven", "motion"});
  ObjectSpec s;
  s.where = o.where();
  s.name = o.required("name").as<std::string>();
  if (s.name.empty() || s.name.find_first_of(" \t\"<>&'") != std::string::npos)
    o["name"].fail("expected a name without spaces, quotes or <>&");
  const std::string shape = o.get_choice("shape", "", {"box", "sphere", "cylinder", "capsule", "mesh"});
  if (shape.empty()) o.fail("missing required key 'shape' (box, sphere, cylinder, capsule or mesh)");
  if (shape == "box") {
    s.shape = ObjectSpec::Shape::kBox;
    s.size_m = config_vec3(o, "size_m", Vec3(-1, 0, 0));
    if (!o.has("size_m")) o.fail("a box needs size_m: [north, east, down] edges in metres");
    for (int i = 0; i < 3; ++i)
      if (!(s.size_m[i] > 0)) o["size_m"][static_cast<std::size_t>(i)].fail("expected a positive size");
  } else if (shape == "sphere") {
    s.shape = ObjectSpec::Shape::kSphere;
    s.size_m = Vec3(o.require_double("radius_m", 1e-4, 1e4), 0, 0);
  } else if (shape == "cylinder" || shape == "capsule") {
    s.shape = shape == "cylinder" ? ObjectSpec::Shape::kCylinder : ObjectSpec::Shape::kCapsule;
    s.size_m = Vec3(o.require_double("radius_m", 1e-4, 1e4), 0, o.require_double("height_m", 1e-4, 1e4));
  } else {
    s.shape = ObjectSpec::Shape::kMesh;
    s.mesh_file = resolve(o, "mesh", base_dir, "mesh file");
    const std::string ext = fs::path(s.mesh_file).extension().string();
    if (ext != ".obj" && ext != ".stl" && ext != ".OBJ" && ext != ".STL")
      o["mesh"].fail("expected an .obj or .stl file, got '" + ext + "'");
    s.mesh_scale = o.get_double("scale", 1.0, 1e-6, 1e6);
  }
  s.position_ned_m = config_vec3(o, "position_ned_m", s.position_ned_m);
  s.rpy_deg = config_vec3(o, "rpy_deg", s.rpy_deg);
  if (o.has("rgba")) {
    const std::vector<double> c = o.get_vector("rgba", 4, {});
    for (std::size_t i = 0; i < 4; ++i) {
      if (c[i] < 0 || c[i] > 1) o["rgba"][i].fail("expected a colour component in [0, 1]");
      s.rgba[i] = c[i];
    }
  }
  s.tag = o.get_string("tag", "");
  s.collide = o.get_bool("collide", true);
  s.driven = o.get_bool("driven", false);
  s.motion = read_motion(o["motion"]);
  if (s.driven && s.motion.type != ObjectMotion::Type::kNone)
    o["motion"].fail("an object is either driven from outside or moves on its own, not both");
  return s;
}

}  // namespace

const char* object_shape_name(ObjectSpec::Shape shape) {
  switch (shape) {
    case ObjectSpec::Shape::kBox:
      return "box";
    case ObjectSpec::Shape::kSphere:
      return "sphere";
    case ObjectSpec::Shape::kCylinder:
      return "cylinder";
    case ObjectSpec::Shape::kCapsule:
      return "capsule";
    case ObjectSpec::Shape::kMesh:
      return "mesh";
  }
  return "?";
}

ObjectSpec read_object_spec(const ConfigNode& node, const std::string& base_dir) {
  if (!node.is_map()) node.fail("expected a map describing an object (name, shape, ...)");
  return read_object(node, base_dir);
}

Vec3 config_vec3(const ConfigNode& parent, const std::string& key, const Vec3& fallback) {
  if (!parent.has(key)) return fallback;
  const std::vector<double> v = parent.get_vector(key, 3, {});
  return Vec3(v[0], v[1], v[2]);
}

std::string find_world_file(const std::string& name_or_path, const std::string& base_dir) {
  const ConfigNode n = ConfigNode::load_string("file: '" + name_or_path + "'", "world");
  return resolve(n, "file", base_dir, "world file");
}

WorldConfig read_world_config(const ConfigNode& node, const std::string& base_dir) {
  WorldConfig c;
  if (!node.defined()) return c;
  if (!node.is_map()) node.fail("expected a map (file, objects, terrain, sounds, areas, vehicle_collisions)");
  node.expect_keys({"address", "file", "vehicle_collisions", "terrain", "objects", "sounds", "areas", "lighting",
                    "randomize", "time_of_day", "date"});
  c.where = node.where();
  if (node.has("time_of_day")) {
    if (node.has("lighting")) node["time_of_day"].fail("give lighting (a preset) or time_of_day (the sun), not both");
    const std::string t = node.get_string("time_of_day", "");
    int hh = -1, mm = -1;
    char extra = 0;
    if (std::sscanf(t.c_str(), "%d:%d%c", &hh, &mm, &extra) != 2 || hh < 0 || hh > 24 || mm < 0 || mm > 59 ||
        (hh == 24 && mm != 0))
      node["time_of_day"].fail("expected HH:MM (local solar time, 00:00 to 24:00), got '" + t + "'");
    c.solar_hours = hh + mm / 60.0;
  }
  if (node.has("date")) {
    if (!node.has("time_of_day")) node["date"].fail("a date needs a time_of_day");
    const std::string d = node.get_string("date", "");
    int month = 0, day = 0;
    char extra = 0;
    static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (std::sscanf(d.c_str(), "%d-%d%c", &month, &day, &extra) != 2 || month < 1 || month > 12 || day < 1 ||
        day > kDays[month - 1])
      node["date"].fail("expected MM-DD (a month and a day), got '" + d + "'");
    c.day_of_year = day;
    for (int k = 0; k + 1 < month; ++k) c.day_of_year += kDays[k];
  }
  if (node.has("randomize")) {
    const ConfigNode r = node["randomize"];
    if (!r.is_map()) r.fail("expected {seed, geoms: [names], colour: 0..1, materials: true|false}");
    r.expect_keys({"seed", "geoms", "colour", "materials"});
    c.randomize.seed = static_cast<std::uint64_t>(r.get_int("seed", 0, 0, (1LL << 62)));
    const ConfigNode g = r["geoms"];
    if (!g.defined() || !g.is_sequence() || g.size() == 0) r.fail("'geoms' must list the geoms to change by name");
    for (std::size_t i = 0; i < g.size(); ++i) {
      const std::string name = g[i].as<std::string>();
      if (name.empty() || name.find('*') < name.size() - 1)
        g[i].fail("expected a geom name, or a prefix ending in '*'");
      c.randomize.geoms.push_back(name);
    }
    c.randomize.colour = r.get_double("colour", 0.0, 0.0, 1.0);
    c.randomize.materials = r.get_bool("materials", false);
    if (!c.randomize.any()) r.fail("nothing to change: give colour > 0 or materials: true");
  }
  if (node.has("lighting")) {
    c.lighting = node.get_string("lighting", c.lighting);
    bool known = false;
    std::string names;
    for (const char* p : kLightingPresets) {
      known = known || c.lighting == p;
      names += names.empty() ? p : std::string(", ") + p;
    }
    if (!known) node["lighting"].fail("unknown lighting preset '" + c.lighting + "' (one of: " + names + ")");
  }
  if (node.has("address")) {
    c.address = node.get_string("address", "");
    if (c.address.find(':') == std::string::npos) node["address"].fail("expected host:port of a hilsim-world");
    for (const char* k : {"file", "vehicle_collisions", "terrain", "objects", "sounds", "areas"})
      if (node.has(k))
        node[k].fail(std::string("'") + k + "' belongs to the hilsim-world at " + c.address + ", not here");
    return c;
  }
  if (node.has("file")) c.file = resolve(node, "file", base_dir, "world file");
  c.vehicle_collisions = node.get_bool("vehicle_collisions", false);

  const ConfigNode t = node["terrain"];
  if (t.defined()) {
    t.expect_keys({"heightmap", "size_m", "height_m", "position_ned_m"});
    c.terrain.heightmap = resolve(t, "heightmap", base_dir, "height map");
    if (fs::path(c.terrain.heightmap).extension() != ".png") t["heightmap"].fail("expected a .png height map");
    const std::vector<double> size = t.get_vector("size_m", 2, {c.terrain.size_x_m, c.terrain.size_y_m});
    if (!(size[0] > 0) || !(size[1] > 0)) t["size_m"].fail("expected positive sizes [north, east]");
    c.terrain.size_x_m = size[0];
    c.terrain.size_y_m = size[1];
    c.terrain.height_m = t.get_double("height_m", c.terrain.height_m, 1e-3, 1e4);
    c.terrain.position_ned_m = config_vec3(t, "position_ned_m", Vec3::Zero());
  }

  std::set<std::string> names;
  const ConfigNode objs = node["objects"];
  if (objs.defined()) {
    if (!objs.is_sequence()) objs.fail("expected a list of objects");
    for (std::size_t i = 0; i < objs.size(); ++i) {
      c.objects.push_back(read_object(objs[i], base_dir));
      if (!names.insert(c.objects.back().name).second)
        objs[i]["name"].fail("duplicate object name '" + c.objects.back().name + "'");
    }
  }
  const ConfigNode snd = node["sounds"];
  if (snd.defined()) {
    if (!snd.is_sequence()) snd.fail("expected a list of sound sources");
    for (std::size_t i = 0; i < snd.size(); ++i) {
      const ConfigNode s = snd[i];
      s.expect_keys({"name", "position_ned_m", "attached_to", "power_w", "occlusion_factor"});
      SoundSpec sp;
      sp.name = s.required("name").as<std::string>();
      sp.position_ned_m = config_vec3(s, "position_ned_m", Vec3::Zero());
      sp.attached_to = s.get_string("attached_to", "");
      if (!sp.attached_to.empty() && names.count(sp.attached_to) == 0)
        s["attached_to"].fail("no object named '" + sp.attached_to + "' in world.objects");
      sp.power_w = s.get_double("power_w", sp.power_w, 0.0, 1e6);
      sp.occlusion_factor = s.get_double("occlusion_factor", sp.occlusion_factor, 0.0, 1.0);
      c.sounds.push_back(sp);
    }
  }
  const ConfigNode areas = node["areas"];
  if (areas.defined()) {
    if (!areas.is_sequence()) areas.fail("expected a list of areas");
    for (std::size_t i = 0; i < areas.size(); ++i) {
      const ConfigNode a = areas[i];
      a.expect_keys({"name", "center_ned_m", "size_m"});
      AreaSpec ar;
      ar.name = a.required("name").as<std::string>();
      ar.center_ned_m = config_vec3(a, "center_ned_m", Vec3::Zero());
      if (!a.has("size_m")) a.fail("missing required key 'size_m' ([north, east, down] edges)");
      ar.size_m = config_vec3(a, "size_m", Vec3::Ones());
      if ((ar.size_m.array() <= 0).any()) a["size_m"].fail("expected positive sizes");
      c.areas.push_back(ar);
    }
  }
  return c;
}

}  // namespace hilsim::world
