#pragma once
// The ground-station thread (paper Fig. 8): the Data Router for everything
// that is not HIL traffic. It owns the router, the ground-station,
// companion and extra endpoints (on its own reactor) and one QueueLink per
// vehicle; periodically (every period_ns) it routes what the vehicles'
// autopilots said and wakes the shards whose autopilots got frames. HIL
// traffic never passes here, so it never waits behind telemetry.
//
// Thread safety: construct and attach on the main thread before start();
// then everything runs on the ground-station thread.

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "io/reactor.h"
#include "router/endpoint_link.h"
#include "router/queue_link.h"
#include "router/router.h"
#include "router/tlog.h"
#include "runtime/shard.h"
#include "runtime/telemetry_board.h"

namespace hilsim::runtime {

struct GroundStationOptions {
  TimeNs period_ns = 1 * kNsPerMs;
  bool realtime = true;
  std::string tlog;  // write every routed frame here when set
};

class GroundStation {
 public:
  explicit GroundStation(GroundStationOptions options);
  ~GroundStation();

  // a network endpoint (spec as io::parse_endpoint_spec reads it); throws naming the spec.
  // Returns its local port (the OS's pick for port 0; 0 for a serial device or an unbound client)
  std::uint16_t add_endpoint(const std::string& spec, const router::AttachOptions& options = {});
  // a vehicle's queue link and the shard that serves it
  void add_vehicle(router::QueueLink& link, Shard& shard);
  // what the router hears the vehicles say, for viewers (before start; not owned)
  void set_telemetry_board(TelemetryBoard* board) { board_ = board; }

  void start();
  void request_stop();
  void join();

  // after join(): router and endpoint statistics
  std::string format_stats() const;
  const router::Router& router() const { return router_; }

 private:
  void tick();

  GroundStationOptions options_;
  io::Reactor reactor_;
  router::Router router_;
  router::EndpointHub hub_;
  std::unique_ptr<router::TlogWriter> tlog_;
  TelemetryBoard* board_ = nullptr;
  struct VehicleLink {
    router::QueueLink* link;
    Shard* shard;
    std::uint64_t tx_seen;
  };
  std::vector<VehicleLink> vehicles_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

}  // namespace hilsim::runtime
