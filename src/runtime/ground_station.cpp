#include "runtime/ground_station.h"

#include <stdexcept>

#include "io/clock.h"
#include "io/endpoint_spec.h"
#include "runtime/realtime.h"

namespace hilsim::runtime {

GroundStation::GroundStation(GroundStationOptions options) : options_(std::move(options)), hub_(router_) {
  if (!options_.tlog.empty()) tlog_ = std::make_unique<router::TlogWriter>(options_.tlog);
  router_.set_tap([this](const router::Link&, const mavlink::Frame& f) {
    if (tlog_) tlog_->write(f, router::unix_time_us());
    if (board_) board_->observe(f, io::monotonic_now_ns());
  });
}

GroundStation::~GroundStation() {
  request_stop();
  join();
}

std::uint16_t GroundStation::add_endpoint(const std::string& spec, const router::AttachOptions& options) {
  return hub_.attach(io::make_endpoint(reactor_, io::parse_endpoint_spec(spec)), options).local_port();
}

void GroundStation::add_vehicle(router::QueueLink& link, Shard& shard) {
  router_.add_link(link);
  vehicles_.push_back({&link, &shard, 0});
}

void GroundStation::start() {
  reactor_.add_timer(options_.period_ns, [this] { tick(); });
  thread_ = std::thread([this] {
    configure_current_thread(ThreadRole::kGroundStation, "hilsim-gs", options_.realtime);
    while (!stop_.load(std::memory_order_acquire)) reactor_.run_once(100);
    tick();  // route what is left
    if (tlog_) tlog_->flush();
  });
}

void GroundStation::tick() {
  for (VehicleLink& v : vehicles_) v.link->drain(router_);
  // wake each shard whose autopilot got frames since the last tick
  Shard* last = nullptr;
  for (VehicleLink& v : vehicles_) {
    if (v.link->stats.tx_frames != v.tx_seen) {
      v.tx_seen = v.link->stats.tx_frames;
      if (v.shard != last) v.shard->notify_outgoing();
      last = v.shard;
    }
  }
}

void GroundStation::request_stop() {
  stop_.store(true, std::memory_order_release);
  reactor_.stop();
}

void GroundStation::join() {
  if (thread_.joinable()) thread_.join();
}

std::string GroundStation::format_stats() const { return hub_.format_stats() + router_.format_stats(); }

}  // namespace hilsim::runtime
