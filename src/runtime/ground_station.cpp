#include "runtime/ground_station.h"

#include <cstdio>
#include <stdexcept>

#include "io/clock.h"
#include "io/endpoint_spec.h"
#include "runtime/realtime.h"

namespace hilsim::runtime {
namespace {
constexpr std::size_t kMaxFramesPerPass = 1024;  // per vehicle: one chatty autopilot cannot hold the thread
}  // namespace

GroundStation::GroundStation(GroundStationOptions options) : options_(std::move(options)), hub_(router_) {
  if (!options_.tlog.empty()) tlog_ = std::make_unique<router::TlogWriter>(options_.tlog);
  router_.set_tap([this](const router::Link&, const mavlink::Frame& f) {
    if (tlog_ && !tlog_->failed()) {
      tlog_->write(f, router::unix_time_us());
      if (tlog_->failed())
        std::fprintf(stderr, "hilsim: %s; the run goes on without the tlog (%llu frames in it)\n",
                     tlog_->error().c_str(), static_cast<unsigned long long>(tlog_->frames()));
    }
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
  link.set_doorbell(&bell_);
  vehicles_.push_back({&link, &shard, 0});
}

void GroundStation::start() {
  notifier_ = std::make_unique<io::EventNotifier>(reactor_, [this] { on_bell(); });
  bell_.bind(*notifier_);
  pass_timer_ = reactor_.add_standby_timer([this] {
    pass_armed_ = false;
    pass();
  });
  thread_ = std::thread([this] {
    configure_current_thread(ThreadRole::kGroundStation, "hilsim-gs", options_.realtime);
    // posts made before the thread ran (the bell may have rung unheard)
    pass();
    while (!stop_.load(std::memory_order_acquire)) {
      reactor_.run_once(-1);  // request_stop() wakes it: no timeout to poll at
      // frames the endpoints just routed to vehicles: wake their shards
      wake_shards();
    }
    pass();  // route what is left
    if (tlog_ && !tlog_->failed() && !tlog_->flush())
      std::fprintf(stderr, "hilsim: %s (%llu frames in it)\n", tlog_->error().c_str(),
                   static_cast<unsigned long long>(tlog_->frames()));
  });
}

void GroundStation::on_bell() {
  if (pass_armed_) return;  // a pass is due at the period mark; the bell stays pressed till then
  const TimeNs now = reactor_.now_ns();
  if (now - last_pass_ns_ >= options_.period_ns) {
    pass();
  } else {
    pass_armed_ = true;
    reactor_.arm_timer_at(pass_timer_, last_pass_ns_ + options_.period_ns);
  }
}

void GroundStation::pass() {
  last_pass_ns_ = reactor_.now_ns();
  passes_.fetch_add(1, std::memory_order_relaxed);
  // quiet first: a post from now on rings again, so nothing is left waiting
  bell_.quiet();
  bool more = false;
  for (VehicleLink& v : vehicles_) more = v.link->drain(router_, kMaxFramesPerPass) == kMaxFramesPerPass || more;
  wake_shards();
  if (more && !pass_armed_) {
    // a link had more than one pass takes: the rest at the next mark
    pass_armed_ = true;
    reactor_.arm_timer_at(pass_timer_, last_pass_ns_ + options_.period_ns);
  }
}

void GroundStation::wake_shards() {
  // wake each shard whose autopilot got frames since the last look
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
