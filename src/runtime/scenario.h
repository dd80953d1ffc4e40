#pragma once
// A scenario: everything one `hilsim run FILE` needs — the origin, the
// simulation rate and synchronization mode, the vehicles with their models,
// poses, sensor overrides and autopilot links, and the ground-station,
// companion and extra router endpoints. Read from YAML in one place
// (load_scenario), validated with errors that name the file, line and key;
// fleets (`count` + formation) are expanded here with PX4's instance
// numbering: instance N gets sysid N+1, simulator port 4560+N and
// offboard port 14540+N.
//
// Thread safety: plain values.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/config.h"
#include "render/camera_model.h"
#include "router/link_impairment.h"
#include "router/link_signing.h"
#include "runtime/fault_schedule.h"
#include "world/world_config.h"

namespace hilsim::runtime {

enum class SyncMode { kLockstep, kBoardDriven, kSimulatorDriven };
enum class LinkKind { kNone, kPx4SitlTcp, kPx4SitlUdp, kPx4HitlSerial, kArduPilotJson };
enum class ExecutorKind { kThreads, kSharded };

const char* to_string(SyncMode);
const char* to_string(LinkKind);

struct Origin {
  double lat_deg = 47.397742;  // PX4's default SITL home (Zurich)
  double lon_deg = 8.545594;
  double alt_m = 488.0;
};

struct Pose {
  double north_m = 0, east_m = 0, down_m = 0;
  double yaw_deg = 0;
};

// link impairments on a router endpoint (router/link_impairment.h), read from
//   impair: {loss_pct: 5, latency_ms: 40, jitter_ms: 10, duplicate_pct: 0,
//            reorder_pct: 0, rate_kbps: 0, seed: N, direction: both | in | out}
// `in`: what the endpoint's peer says, on its way to the router; `out`: what
// the peer is sent. Seeds default to the scenario's seed and the endpoint's place.
struct LinkImpairments {
  router::ImpairmentConfig in, out;
};

struct LinkConfig {
  LinkKind kind = LinkKind::kPx4SitlTcp;
  std::string host = "127.0.0.1";
  int port = 0;  // 0 = the default for the kind and instance
  bool any_port = false;  // `port: any`: the OS picks one at start (listening kinds: px4-sitl, ardupilot-json)
  std::string device;  // serial
  int baud = 921600;
  double hitl_rate_hz = 250;  // sensor rate for simulator-driven HITL
  bool send_ground_truth = true;  // HIL_STATE_QUATERNION when asked (never in HITL)
  double timeout_s = 1.0;  // lockstep wait before a stall is declared
  double warmup_period_s = 0.02;  // lockstep: sensor period before the first actuator message
  // MAVLink other than the HIL messages on this link goes through the Data
  // Router (to ground stations and the companion). Off by default for PX4
  // SITL: PX4 serves its own MAVLink ports (UDP 18570+N -> 14550, 14580+N ->
  // 14540+N) and ignores anything else on its simulator link, so relaying
  // would only give a ground station a second, dead address for the vehicle.
  // On by default for HITL, where the board's one serial link carries all
  // its MAVLink and the router is the path (the paper's Data Router).
  bool route_mavlink = false;
  // `impair: {...}` on the link itself (PX4 links): `in` what the autopilot
  // sends, `out` what it is sent -- a USB hub's or a network's latency, a
  // radio's loss. Loss, duplicates and reordering only where nothing waits
  // for every frame (simulator-driven, e.g. HITL); lockstep takes delays.
  LinkImpairments impair;
};

// a ground station or extra router endpoint: a spec string, or
// {endpoint: SPEC, impair: {...}, signing: {key_file: PATH, require: true,
// sign_outgoing: false, link_id: 0}} (router/link_signing.h; the key file's
// path is relative to the scenario file)
struct RouterEndpointConfig {
  std::string spec;
  LinkImpairments impair;
  router::SigningConfig signing;
};

struct VehicleConfig {
  std::string name;
  int instance = 0;  // PX4 -i N
  int sysid = 1;  // N + 1 unless given; 0 for an engine-only vehicle past 255 (no MAVLink identity)
  std::string model = "x500";  // preset name or path
  Pose pose;
  std::optional<SyncMode> sync;  // overrides the scenario's
  LinkConfig link;
  ConfigNode sensors;  // overrides, read by the sensor config loader
  ConfigNode world_sensors;  // world::read_world_sensors_config (needs a world)
  std::vector<render::CameraConfig> cameras;  // render/camera_model.h (needs a world)
  std::string companion;  // endpoint spec; default udp:127.0.0.1:14540+N
  LinkImpairments companion_impair;  // companion: {endpoint: SPEC, impair: {...}, signing: {...}}
  router::SigningConfig companion_signing;
  std::vector<FaultSpec> faults;  // the scenario's `faults:` for this vehicle (runtime/fault_schedule.h)
};

struct Scenario {
  std::string file;
  std::string name = "scenario";
  Origin origin;
  double sim_rate_hz = 250;
  SyncMode sync = SyncMode::kLockstep;
  double duration_s = 0;  // 0 = run until stopped
  double speed = 0;  // lockstep real-time factor cap: 1 = real time, 0 = unlimited
  std::uint64_t seed = 1;
  ExecutorKind executor = ExecutorKind::kThreads;
  int shards = 2;
  bool realtime = true;  // try SCHED_FIFO / affinity / mlockall
  double spin_us = 100;  // simulator-driven: spin this long before each deadline (less jitter, more CPU)
  // simulator-driven: vehicle k of n sends at k/n of the period instead of all at once
  // (each on its own wake-up: steadier periods, more CPU)
  bool spread_ticks = false;
  ConfigNode environment;  // gravity, magnetic field, wind (sim::read_environment_config)
  std::vector<VehicleConfig> vehicles;
  std::vector<RouterEndpointConfig> ground_stations;  // default udp:127.0.0.1:14550
  std::vector<RouterEndpointConfig> endpoints;  // extra router endpoints
  // the synthetic world (src/world); without a `world:` section vehicles fly
  // over a flat ground plane and touch nothing
  bool has_world = false;
  world::WorldConfig world;
};

// default simulator port for a link kind and PX4/ArduPilot instance
int default_link_port(LinkKind kind, int instance);

// throws ConfigError naming file, line, key and what was expected
Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name);

}  // namespace hilsim::runtime
