#include "router/route_command.h"

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

#include "common/config.h"
#include "io/endpoint_spec.h"
#include "io/io_error.h"
#include "io/pollable.h"
#include "io/reactor.h"
#include "router/endpoint_link.h"
#include "router/tlog.h"

namespace hilsim::router {
namespace {

double parse_seconds(const std::string& flag, const std::string& v) {
  std::size_t used = 0;
  double d = -1;
  try {
    d = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || d < 0) throw std::invalid_argument(flag + ": expected a number of seconds, got '" + v + "'");
  return d;
}

// NAME:RULES -> (NAME, Filter)
std::pair<std::string, Filter> parse_named_filter(const std::string& flag, const std::string& v) {
  const std::size_t colon = v.find(':');
  if (colon == std::string::npos || colon == 0)
    throw std::invalid_argument(flag + ": expected NAME:RULES (e.g. gcs:block-msgid=30,31), got '" + v + "'");
  return {v.substr(0, colon), Filter::parse(v.substr(colon + 1))};
}

// SIGINT/SIGTERM stop the loop, SIGUSR1 prints statistics
class SignalWatch final : public io::Pollable {
 public:
  SignalWatch(io::Reactor& reactor, std::function<void()> on_stats) : reactor_(reactor), on_stats_(on_stats) {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGUSR1);
    sigprocmask(SIG_BLOCK, &set, &old_);
    fd_ = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
    if (fd_ < 0) throw io::IoError("route: signalfd failed");
    reactor_.add(*this);
  }
  ~SignalWatch() override {
    reactor_.remove(*this);
    close(fd_);
    sigprocmask(SIG_SETMASK, &old_, nullptr);
  }
  int fd() const override { return fd_; }
  void handle_read() override {
    signalfd_siginfo info{};
    while (read(fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      if (info.ssi_signo == SIGUSR1)
        on_stats_();
      else
        reactor_.stop();
    }
  }

 private:
  io::Reactor& reactor_;
  std::function<void()> on_stats_;
  int fd_ = -1;
  sigset_t old_{};
};

}  // namespace

RouteOptions parse_route_args(const std::vector<std::string>& args) {
  RouteOptions o;
  std::vector<std::pair<std::string, Filter>> out_filters, in_filters;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + ": missing value");
      return args[++i];
    };
    if (a == "--config") {
      const ConfigNode root = ConfigNode::load_file(value());
      root.expect_keys({"endpoints", "tlog", "stats_interval_s"});
      const ConfigNode eps = root.required("endpoints");
      if (!eps.is_sequence()) eps.fail("expected a list of endpoints");
      for (std::size_t k = 0; k < eps.size(); ++k) {
        const ConfigNode e = eps[k];
        e.expect_keys({"name", "spec", "in_filter", "out_filter"});
        RouteEndpointOptions ep;
        ep.spec = e.required("spec").as<std::string>();
        try {
          ep.name = io::parse_endpoint_spec(ep.spec).name;
        } catch (const std::invalid_argument& err) {
          e["spec"].fail(err.what());
        }
        ep.name = e.get_string("name", ep.name);
        ep.in_filter = Filter::from_config(e["in_filter"]);
        ep.out_filter = Filter::from_config(e["out_filter"]);
        o.endpoints.push_back(std::move(ep));
      }
      o.tlog = root.get_string("tlog", o.tlog);
      o.stats_interval_s = root.get_double("stats_interval_s", o.stats_interval_s, 0, 86400);
    } else if (a == "--tlog") {
      o.tlog = value();
    } else if (a == "--stats") {
      o.stats_interval_s = parse_seconds(a, value());
    } else if (a == "--duration") {
      o.duration_s = parse_seconds(a, value());
    } else if (a == "--filter") {
      out_filters.push_back(parse_named_filter(a, value()));
    } else if (a == "--in-filter") {
      in_filters.push_back(parse_named_filter(a, value()));
    } else if (a.rfind("--", 0) == 0) {
      throw std::invalid_argument("unknown option '" + a + "'");
    } else {
      RouteEndpointOptions ep;
      ep.spec = a;
      ep.name = io::parse_endpoint_spec(a).name;  // validates the spec now
      o.endpoints.push_back(std::move(ep));
    }
  }
  if (o.endpoints.empty()) throw std::invalid_argument("no endpoints given (e.g. udp-server:127.0.0.1:14550)");
  auto apply = [&](auto& list, bool out) {
    for (auto& [name, filter] : list) {
      bool found = false;
      for (auto& ep : o.endpoints)
        if (ep.name == name) {
          (out ? ep.out_filter : ep.in_filter) = filter;
          found = true;
        }
      if (!found) throw std::invalid_argument("filter for unknown endpoint '" + name + "'");
    }
  };
  apply(out_filters, true);
  apply(in_filters, false);
  return o;
}

int run_route(const RouteOptions& o) {
  io::Reactor reactor;
  Router router;
  EndpointHub hub(router);
  std::unique_ptr<TlogWriter> tlog;
  if (!o.tlog.empty()) {
    tlog = std::make_unique<TlogWriter>(o.tlog);
    router.set_tap([&](const Link&, const mavlink::Frame& f) { tlog->write(f, unix_time_us()); });
  }
  for (const auto& ep : o.endpoints) {
    io::EndpointSpec spec = io::parse_endpoint_spec(ep.spec);
    spec.name = ep.name;
    AttachOptions opts;
    opts.in_filter = ep.in_filter;
    opts.out_filter = ep.out_filter;
    io::Endpoint& e = hub.attach(io::make_endpoint(reactor, spec), opts);
    std::fprintf(stderr, "route: %s: %s%s%s\n", e.name().c_str(), e.description().c_str(),
                 ep.out_filter.empty() ? "" : ("  out-filter " + ep.out_filter.describe()).c_str(),
                 ep.in_filter.empty() ? "" : ("  in-filter " + ep.in_filter.describe()).c_str());
  }
  auto print_stats = [&] {
    std::fprintf(stderr, "route: statistics\n%s%s", hub.format_stats().c_str(), router.format_stats().c_str());
    if (tlog) tlog->flush();
  };
  SignalWatch signals(reactor, print_stats);
  if (o.stats_interval_s > 0) reactor.add_timer(s_to_ns(o.stats_interval_s), print_stats);
  if (o.duration_s > 0) reactor.add_oneshot_timer(s_to_ns(o.duration_s), [&] { reactor.stop(); });
  reactor.run();
  print_stats();
  return 0;
}

int route_main(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::fputs(
        "usage: hilsim route [--config FILE] [--tlog FILE] [--stats S] [--duration S]\n"
        "                    [--filter NAME:RULES] [--in-filter NAME:RULES] ENDPOINT...\n"
        "  ENDPOINT: [NAME=]udp-server:HOST:PORT | udp:HOST:PORT | tcp-server:HOST:PORT | tcp:HOST:PORT\n"
        "            | serial:DEVICE:BAUD\n"
        "  RULES:    allow-msgid=ID,..;block-msgid=ID,..;allow-src=SYSID,..;block-src=SYSID,..\n",
        args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  try {
    return run_route(parse_route_args(args));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim route: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace hilsim::router
