#pragma once
// The ground-station thread (paper Fig. 8): the Data Router for everything
// that is not HIL traffic. It owns the router, the ground-station,
// companion and extra endpoints (on its own reactor) and one QueueLink per
// vehicle. It sleeps until there is traffic: a vehicle's post rings the
// links' doorbell (an eventfd), and the thread routes what the vehicles'
// autopilots said -- at once, or, when it routed less than period_ns ago,
// at that mark (bursts from many vehicles cost one pass per period) -- and
// wakes the shards whose autopilots got frames. An idle ground station
// does not wake. HIL traffic never passes here, so it never waits behind
// telemetry.
//
// Thread safety: construct and attach on the main thread before start();
// then everything runs on the ground-station thread.

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "io/event_notifier.h"
#include "io/reactor.h"
#include "router/endpoint_link.h"
#include "router/queue_link.h"
#include "router/router.h"
#include "router/tlog.h"
#include "runtime/shard.h"
#include "runtime/telemetry_board.h"

namespace hilsim::runtime {

struct GroundStationOptions {
  TimeNs period_ns = 1 * kNsPerMs;  // at most one routing pass per period (the latency bound under load)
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
  // after join(): each endpoint's frames, parser errors, drops and impairments
  std::string format_endpoint_stats() const { return hub_.format_stats(); }
  const router::Router& router() const { return router_; }
  // routing passes run so far (how often the thread woke to route); any thread
  std::uint64_t passes() const { return passes_.load(std::memory_order_relaxed); }

 private:
  class Bell final : public router::Doorbell {
   public:
    void bind(io::EventNotifier& n) { notifier_ = &n; }

   private:
    void ring() override { notifier_->notify(); }
    io::EventNotifier* notifier_ = nullptr;
  };
  void on_bell();
  void pass();
  void wake_shards();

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
  Bell bell_;
  std::unique_ptr<io::EventNotifier> notifier_;
  io::TimerId pass_timer_ = io::kNoTimer;
  bool pass_armed_ = false;
  TimeNs last_pass_ns_ = 0;
  std::atomic<std::uint64_t> passes_{0};
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

}  // namespace hilsim::runtime
