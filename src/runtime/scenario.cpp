#include "runtime/scenario.h"

#include "render/camera_model.h"

#include <filesystem>

#include <cmath>
#include <fstream>
#include <sstream>
#include <set>

namespace hilsim::runtime {
namespace {

SyncMode parse_sync(const ConfigNode& node, const std::string& key, SyncMode fallback) {
  const std::string s = node.get_choice(key, "", {"lockstep", "board-driven", "simulator-driven"});
  if (s.empty()) return fallback;
  if (s == "lockstep") return SyncMode::kLockstep;
  if (s == "board-driven") return SyncMode::kBoardDriven;
  return SyncMode::kSimulatorDriven;
}

LinkImpairments parse_impairments(const ConfigNode& n, std::uint64_t default_seed);

LinkConfig parse_link(const ConfigNode& node, std::uint64_t impair_seed) {
  LinkConfig link;
  if (!node.defined()) return link;
  node.expect_keys({"kind", "host", "port", "device", "baud", "rate_hz", "ground_truth", "timeout_s", "warmup_period_s",
                    "route_mavlink", "impair"});
  const std::string kind =
      node.get_choice("kind", "px4-sitl", {"none", "px4-sitl", "px4-sitl-udp", "px4-hitl", "ardupilot-json"});
  if (kind == "none")
    link.kind = LinkKind::kNone;
  else if (kind == "px4-sitl")
    link.kind = LinkKind::kPx4SitlTcp;
  else if (kind == "px4-sitl-udp")
    link.kind = LinkKind::kPx4SitlUdp;
  else if (kind == "px4-hitl")
    link.kind = LinkKind::kPx4HitlSerial;
  else
    link.kind = LinkKind::kArduPilotJson;
  link.host = node.get_string("host", link.host);
  // `port: any`: the OS picks a free port at start (VehicleSession::bound_port()); for tests and
  // programs that start their autopilot themselves and tell it the port
  if (node.has("port") && node["port"].is_scalar() && node.get_string("port", "") == "any")
    link.any_port = true;
  else
    link.port = static_cast<int>(node.get_int("port", 0, 0, 65535));
  link.device = node.get_string("device", "");
  link.baud = static_cast<int>(node.get_int("baud", link.baud, 9600, 3000000));
  link.hitl_rate_hz = node.get_double("rate_hz", link.hitl_rate_hz, 1, 4000);
  // HIL_STATE_QUATERNION would overwrite a real board's estimates: off for HITL
  link.send_ground_truth = node.get_bool("ground_truth", link.kind != LinkKind::kPx4HitlSerial);
  link.timeout_s = node.get_double("timeout_s", link.timeout_s, 0.001, 60);
  link.warmup_period_s = node.get_double("warmup_period_s", link.warmup_period_s, 0.0001, 1);
  link.route_mavlink = node.get_bool("route_mavlink", link.kind == LinkKind::kPx4HitlSerial);
  if (link.route_mavlink && link.kind == LinkKind::kArduPilotJson)
    node["route_mavlink"].fail("an ArduPilot JSON physics link carries no MAVLink to route");
  if (link.any_port && link.kind != LinkKind::kPx4SitlTcp && link.kind != LinkKind::kArduPilotJson)
    node["port"].fail("'any' needs a link hilsim listens on (px4-sitl, ardupilot-json); this one connects out");
  if (link.kind == LinkKind::kPx4HitlSerial && link.device.empty())
    node.fail("a px4-hitl link needs 'device' (e.g. /dev/ttyACM0)");
  if (link.kind == LinkKind::kPx4HitlSerial && link.send_ground_truth)
    node["ground_truth"].fail(
        "ground truth (HIL_STATE_QUATERNION) must stay off in HITL: it overwrites the board's estimates");
  if (node.has("impair")) {
    if (link.kind == LinkKind::kNone || link.kind == LinkKind::kArduPilotJson)
      node["impair"].fail("link impairments act on MAVLink frames: a px4-sitl, px4-sitl-udp or px4-hitl link");
    link.impair = parse_impairments(node["impair"], impair_seed);
  }
  return link;
}

Pose parse_pose(const ConfigNode& node) {
  Pose p;
  if (!node.defined()) return p;
  node.expect_keys({"north_m", "east_m", "down_m", "yaw_deg"});
  p.north_m = node.get_double("north_m", 0, -1e6, 1e6);
  p.east_m = node.get_double("east_m", 0, -1e6, 1e6);
  p.down_m = node.get_double("down_m", 0, -1e5, 1e5);
  p.yaw_deg = node.get_double("yaw_deg", 0, -360, 360);
  return p;
}

// offset of fleet member i for a formation centred on the entry's pose
Pose formation_pose(const ConfigNode& formation, const Pose& base, int i, int count) {
  Pose p = base;
  if (!formation.defined()) {
    p.east_m += 2.0 * i;  // default: a line, 2 m apart
    return p;
  }
  formation.expect_keys({"shape", "spacing_m", "radius_m", "columns"});
  const std::string shape = formation.get_choice("shape", "line", {"line", "grid", "circle"});
  const double spacing = formation.get_double("spacing_m", 2.0, 0.5, 1000);
  if (shape == "line") {
    p.east_m += spacing * i;
  } else if (shape == "grid") {
    const int cols =
        static_cast<int>(formation.get_int("columns", static_cast<long long>(std::ceil(std::sqrt(count))), 1, 1000));
    p.north_m += spacing * (i / cols);
    p.east_m += spacing * (i % cols);
  } else {
    // circle: radius chosen so neighbours are `spacing` apart unless given
    const double r = formation.get_double("radius_m", std::max(spacing, spacing * count / (2.0 * M_PI)), 0.5, 1e5);
    const double a = 2.0 * M_PI * i / count;
    p.north_m += r * std::cos(a);
    p.east_m += r * std::sin(a);
  }
  return p;
}

LinkImpairments parse_impairments(const ConfigNode& n, std::uint64_t default_seed) {
  LinkImpairments out;
  if (!n.defined()) return out;
  if (!n.is_map()) n.fail("expected a map such as {loss_pct: 5, latency_ms: 40}");
  n.expect_keys({"loss_pct", "duplicate_pct", "reorder_pct", "latency_ms", "jitter_ms", "rate_kbps", "max_queue_frames",
                 "seed", "direction"});
  router::ImpairmentConfig c;
  c.loss_pct = n.get_double("loss_pct", 0, 0, 100);
  c.duplicate_pct = n.get_double("duplicate_pct", 0, 0, 100);
  c.reorder_pct = n.get_double("reorder_pct", 0, 0, 100);
  c.latency_ms = n.get_double("latency_ms", 0, 0, 600000);
  c.jitter_ms = n.get_double("jitter_ms", 0, 0, 60000);
  c.rate_kbps = n.get_double("rate_kbps", 0, 0, 1e7);
  c.max_queue_frames = static_cast<std::size_t>(n.get_int("max_queue_frames", 512, 2, 1 << 20));
  c.seed = static_cast<std::uint64_t>(n.get_int("seed", static_cast<long long>(default_seed), 0, (1ll << 62)));
  const std::string dir = n.get_choice("direction", "both", {"both", "in", "out"});
  if (dir != "out") out.in = c;
  if (dir != "in") {
    out.out = c;
    out.out.seed = c.seed + 0x5eed;  // the two ways lose different frames
  }
  return out;
}

std::string parse_endpoint_spec_text(const ConfigNode& node) {
  const std::string spec = node.as<std::string>();
  if (spec.find(':') == std::string::npos)
    node.fail("expected an endpoint 'KIND:ADDRESS:PORT' (udp, udp-server, tcp, tcp-server, serial), got '" + spec +
              "'");
  return spec;
}

router::SigningConfig parse_signing(const ConfigNode& n) {
  router::SigningConfig c;
  if (!n.defined()) return c;
  if (!n.is_map()) n.fail("expected a map such as {key_file: gcs.key, require: true}");
  n.expect_keys({"key_file", "require", "sign_outgoing", "link_id"});
  std::filesystem::path key = n.required("key_file").as<std::string>();
  if (key.is_relative()) key = std::filesystem::path(n.file()).parent_path() / key;
  c.key_file = key.string();
  c.require = n.get_bool("require", c.require);
  c.sign_outgoing = n.get_bool("sign_outgoing", c.sign_outgoing);
  c.link_id = static_cast<std::uint8_t>(n.get_int("link_id", 0, 0, 255));
  // a bad key is a bad scenario: found now, with the file named
  try {
    (void)router::load_signing_key(c.key_file, c.link_id);
  } catch (const std::runtime_error& e) {
    n["key_file"].fail(e.what());
  }
  return c;
}

// a spec string, or {endpoint: SPEC, impair: {...}, signing: {...}}
RouterEndpointConfig parse_router_endpoint(const ConfigNode& node, std::uint64_t default_seed) {
  RouterEndpointConfig e;
  if (node.is_map()) {
    node.expect_keys({"endpoint", "impair", "signing"});
    e.spec = parse_endpoint_spec_text(node.required("endpoint"));
    e.impair = parse_impairments(node["impair"], default_seed);
    e.signing = parse_signing(node["signing"]);
  } else {
    e.spec = parse_endpoint_spec_text(node);
  }
  return e;
}

std::vector<RouterEndpointConfig> parse_endpoint_list(const ConfigNode& node, std::uint64_t seed,
                                                      std::uint64_t stream) {
  std::vector<RouterEndpointConfig> out;
  if (!node.defined()) return out;
  if (!node.is_sequence()) node.fail("expected a list of endpoints such as 'udp:127.0.0.1:14550'");
  for (std::size_t i = 0; i < node.size(); ++i) out.push_back(parse_router_endpoint(node[i], seed * 1000 + stream + i));
  return out;
}

}  // namespace

const char* to_string(SyncMode m) {
  switch (m) {
    case SyncMode::kLockstep:
      return "lockstep";
    case SyncMode::kBoardDriven:
      return "board-driven";
    case SyncMode::kSimulatorDriven:
      return "simulator-driven";
  }
  return "?";
}

const char* to_string(LinkKind k) {
  switch (k) {
    case LinkKind::kNone:
      return "none";
    case LinkKind::kPx4SitlTcp:
      return "px4-sitl";
    case LinkKind::kPx4SitlUdp:
      return "px4-sitl-udp";
    case LinkKind::kPx4HitlSerial:
      return "px4-hitl";
    case LinkKind::kArduPilotJson:
      return "ardupilot-json";
  }
  return "?";
}

int default_link_port(LinkKind kind, int instance) {
  switch (kind) {
    case LinkKind::kPx4SitlTcp:
    case LinkKind::kPx4SitlUdp:
      return 4560 + instance;
    // ArduPilot SITL instance N sends servo packets to 9002 + 10 N
    case LinkKind::kArduPilotJson:
      return 9002 + 10 * instance;
    default:
      return 0;
  }
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name) {
  const ConfigNode root = ConfigNode::load_string(yaml_text, source_name);
  if (!root.is_map()) root.fail("a scenario file must be a YAML map with 'scenario' and 'vehicles'");
  root.expect_keys({"scenario", "environment", "vehicles", "ground_stations", "endpoints", "world", "faults"});

  Scenario sc;
  sc.file = source_name;
  const ConfigNode s = root["scenario"];
  if (s.defined()) {
    s.expect_keys({"name", "origin", "sim_rate_hz", "sync", "duration_s", "speed", "seed", "executor", "shards",
                   "realtime", "spin_us", "spread_ticks"});
    sc.name = s.get_string("name", sc.name);
    if (s.has("origin")) {
      const ConfigNode o = s["origin"];
      o.expect_keys({"lat_deg", "lon_deg", "alt_m"});
      sc.origin.lat_deg = o.require_double("lat_deg", -90, 90);
      sc.origin.lon_deg = o.require_double("lon_deg", -180, 180);
      sc.origin.alt_m = o.get_double("alt_m", 0, -500, 10000);
    }
    sc.sim_rate_hz = s.get_double("sim_rate_hz", sc.sim_rate_hz, 50, 10000);
    sc.sync = parse_sync(s, "sync", sc.sync);
    sc.duration_s = s.get_double("duration_s", 0, 0, 1e7);
    sc.speed = s.get_double("speed", 0, 0, 1000);
    sc.seed = static_cast<std::uint64_t>(s.get_int("seed", 1, 0, (1ll << 62)));
    sc.executor = s.get_choice("executor", "threads", {"threads", "sharded"}) == "sharded" ? ExecutorKind::kSharded
                                                                                           : ExecutorKind::kThreads;
    sc.shards = static_cast<int>(s.get_int("shards", 2, 1, 64));
    sc.realtime = s.get_bool("realtime", true);
    sc.spin_us = s.get_double("spin_us", sc.spin_us, 0, 2000);
    sc.spread_ticks = s.get_bool("spread_ticks", sc.spread_ticks);
  }
  sc.environment = root["environment"];
  if (sc.environment.has("origin")) sc.environment["origin"].fail("the origin belongs in scenario.origin");
  if (root.has("world")) {
    sc.has_world = true;
    sc.world = world::read_world_config(root["world"], std::filesystem::path(source_name).parent_path().string());
    sc.world.latitude_deg = sc.origin.lat_deg;  // where the sun is
  }
  sc.ground_stations = parse_endpoint_list(root["ground_stations"], sc.seed, 100);
  if (!root.has("ground_stations")) sc.ground_stations.push_back({"udp:127.0.0.1:14550", {}, {}});
  sc.endpoints = parse_endpoint_list(root["endpoints"], sc.seed, 200);

  const ConfigNode vehicles = root.required("vehicles");
  if (!vehicles.is_sequence() || vehicles.size() == 0) vehicles.fail("expected a non-empty list of vehicles");
  int next_instance = 0;
  std::set<std::string> names;
  std::set<int> sysids, ports;
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const ConfigNode v = vehicles[i];
    v.expect_keys({"name", "model", "pose", "sync", "link", "sensors", "world_sensors", "cameras", "count", "formation",
                   "instance", "sysid", "companion"});
    const int count = static_cast<int>(v.get_int("count", 1, 1, 1000));
    const std::string base_name = v.get_string("name", "vehicle" + std::to_string(next_instance));
    const Pose base_pose = parse_pose(v["pose"]);
    const int first_instance = static_cast<int>(v.get_int("instance", next_instance, 0, 254));
    for (int k = 0; k < count; ++k) {
      VehicleConfig vc;
      vc.instance = first_instance + k;
      vc.name = count == 1 ? base_name : base_name + std::to_string(k + 1);
      vc.sysid = count == 1 ? static_cast<int>(v.get_int("sysid", vc.instance + 1, 1, 255)) : vc.instance + 1;
      vc.model = v.get_string("model", vc.model);
      vc.pose = count == 1 ? base_pose : formation_pose(v["formation"], base_pose, k, count);
      if (v.has("sync")) vc.sync = parse_sync(v, "sync", sc.sync);
      vc.link = parse_link(v["link"], sc.seed * 1000 + 500 + static_cast<std::uint64_t>(vc.instance));
      {
        // a lockstep peer waits for every frame: a lost one is a stall, not a lossy link
        const bool hitl = vc.link.kind == LinkKind::kPx4HitlSerial;
        const SyncMode sync = vc.sync.value_or(hitl ? SyncMode::kSimulatorDriven : sc.sync);
        const router::ImpairmentConfig* ways[] = {&vc.link.impair.in, &vc.link.impair.out};
        for (const router::ImpairmentConfig* w : ways)
          if (sync != SyncMode::kSimulatorDriven && (w->loss_pct > 0 || w->duplicate_pct > 0 || w->reorder_pct > 0))
            v["link"]["impair"].fail(
                std::string("loss, duplicates and reordering on a ") + to_string(sync) +
                " link would stall it (the autopilot waits for each exchange's sensors): use latency_ms, jitter_ms "
                "and rate_kbps here, or a simulator-driven link (px4-hitl, sync: simulator-driven)");
      }
      if (vc.link.any_port)
        vc.link.port = 0;  // the OS picks one per vehicle
      else if (vc.link.port == 0)
        vc.link.port = default_link_port(vc.link.kind, vc.instance);
      else if (count > 1)  // explicit base port: one per member, spaced as the kind's instances are
        vc.link.port += (vc.link.kind == LinkKind::kArduPilotJson ? 10 : 1) * k;
      vc.sensors = v["sensors"];
      vc.world_sensors = v["world_sensors"];
      vc.cameras = render::read_cameras(v["cameras"], sc.sim_rate_hz);
      if (!vc.cameras.empty() && !root.has("world")) v["cameras"].fail("cameras need a world: add a 'world:' section");
      if (vc.world_sensors.defined() && !root.has("world"))
        v["world_sensors"].fail("world sensors need a world: add a 'world:' section");
      vc.companion = "udp:127.0.0.1:" + std::to_string(14540 + vc.instance);
      if (v["companion"].is_map()) {
        const RouterEndpointConfig e = parse_router_endpoint(v["companion"], sc.seed * 1000 + 300 + vc.instance);
        vc.companion = e.spec;
        vc.companion_impair = e.impair;
        vc.companion_signing = e.signing;
      } else if (v.has("companion")) {
        vc.companion = v["companion"].as<std::string>();
      }
      if (vc.sysid > 255 && vc.link.kind == LinkKind::kNone && vc.cameras.empty() && !vc.world_sensors.defined()) {
        // an engine-only vehicle speaks no MAVLink: past 255 it has no system id and stays off the router
        vc.sysid = 0;
      } else if (vc.sysid > 255) {
        v.fail(
            "fleet numbering runs past system id 255 (only engine-only vehicles -- link: {kind: none}, no "
            "cameras or world sensors -- may go past it)");
      }
      if (!names.insert(vc.name).second) v.fail("duplicate vehicle name '" + vc.name + "'");
      if (vc.sysid != 0 && !sysids.insert(vc.sysid).second)
        v.fail("duplicate system id " + std::to_string(vc.sysid) + " (vehicle '" + vc.name + "')");
      if (vc.link.port != 0 && !ports.insert(vc.link.port).second)
        v.fail("duplicate simulator port " + std::to_string(vc.link.port) + " (vehicle '" + vc.name + "')");
      sc.vehicles.push_back(std::move(vc));
    }
    next_instance = first_instance + count;
  }

  // faults: each names its vehicle (or `all`); with one vehicle the name may be left out
  const ConfigNode faults = root["faults"];
  if (faults.defined() && !faults.is_sequence()) faults.fail("expected a list of faults");
  for (std::size_t i = 0; faults.defined() && i < faults.size(); ++i) {
    const ConfigNode f = faults[i];
    const FaultSpec spec = parse_fault(f, true, 0, 0);
    if (!f.has("vehicle") && sc.vehicles.size() > 1)
      f.fail("which vehicle? add 'vehicle: NAME' (or 'vehicle: all'): the scenario has " +
             std::to_string(sc.vehicles.size()));
    const std::string target = f.get_string("vehicle", sc.vehicles.front().name);
    bool found = false;
    for (VehicleConfig& vc : sc.vehicles)
      if (target == "all" || vc.name == target) {
        vc.faults.push_back(spec);
        found = true;
      }
    if (!found) f["vehicle"].fail("no vehicle named '" + target + "' in this scenario");
  }
  return sc;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

}  // namespace hilsim::runtime
