#include "autopilot/autopilot_node.h"

#include <algorithm>
#include <filesystem>

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "io/clock.h"
#include "io/endpoint_spec.h"
#include "io/udp.h"
#include "mavlink/enums.h"

namespace hilsim::autopilot {

namespace {

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

int parse_int(const std::string& option, const std::string& text, int lo, int hi) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || v < lo || v > hi) {
    throw std::invalid_argument(option + ": '" + text + "' is not an integer in " + std::to_string(lo) + ".." +
                                std::to_string(hi));
  }
  return static_cast<int>(v);
}

double parse_double(const std::string& option, const std::string& text, double lo, double hi) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !(v >= lo && v <= hi)) {
    throw std::invalid_argument(option + ": '" + text + "' is not a number in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  }
  return v;
}

HilMode parse_mode(const std::string& text) {
  if (text == "lockstep") return HilMode::kLockstep;
  if (text == "board-driven" || text == "board") return HilMode::kBoardDriven;
  if (text == "hitl") return HilMode::kHitl;
  throw std::invalid_argument("--mode: '" + text + "' is not one of lockstep, board-driven, hitl");
}

FlightControllerConfig controller_config(const NodeOptions& o) {
  FlightControllerConfig c;
  c.airframe = load_airframe(o.model);
  return c;
}

MavlinkServicesConfig services_config(const NodeOptions& o, int motor_count) {
  MavlinkServicesConfig c;
  c.identity.sysid = static_cast<std::uint8_t>(o.sysid > 0 ? o.sysid : o.instance + 1);
  c.identity.compid = mavlink::MAV_COMP_ID_AUTOPILOT1;
  c.identity.mav_type = mav_type_for_motors(motor_count);
  c.identity.hil = o.mode == HilMode::kHitl;
  return c;
}

HilLinkConfig hil_config(const NodeOptions& o, int motor_count) {
  HilLinkConfig c;
  c.mode = o.mode;
  c.mav_type = mav_type_for_motors(motor_count);
  return c;
}

const char* landed_name(LandedState s) {
  switch (s) {
    case LandedState::kUndefined:
      return "undefined";
    case LandedState::kOnGround:
      return "on ground";
    case LandedState::kInAir:
      return "in air";
    case LandedState::kTakeoff:
      return "taking off";
    case LandedState::kLanding:
      return "landing";
  }
  return "?";
}

// a udp:HOST:PORT spec becomes a UdpClientEndpoint bound to local_port; others via make_endpoint
std::unique_ptr<io::Endpoint> open_endpoint(io::Reactor& reactor, const std::string& name, const std::string& spec_text,
                                            int local_port) {
  io::EndpointSpec spec = io::parse_endpoint_spec(spec_text);
  if (spec.name == spec_text) spec.name = name;
  if (spec.kind == io::EndpointKind::kUdpClient && local_port >= 0) {
    return std::make_unique<io::UdpClientEndpoint>(reactor, spec.name, spec.host, spec.port, io::EndpointConfig{},
                                                   static_cast<std::uint16_t>(local_port));
  }
  return io::make_endpoint(reactor, spec);
}

}  // namespace

std::string airframe_list() {
  namespace fs = std::filesystem;
  std::string out;
  std::error_code ec;
  for (const std::string& dir : default_airframe_search_path()) {
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      try {
        const Airframe a = load_airframe(f.string());
        out += std::to_string(a.id) + "\t" + a.name + "\t" + std::to_string(a.rotor_count()) + " rotors\t" +
               f.string() + "\n";
      } catch (const std::exception& e) {
        out += "?\t?\t\t" + f.string() + ": " + e.what() + "\n";
      }
    }
  }
  return out;
}

std::string node_usage() {
  return "usage: hilsim-autopilot [-i N] [--airframe ID|NAME|FILE] [--hil SPEC | --hitl SPEC] [--mode MODE]\n"
         "                        [--gcs SPEC|none] [--offboard SPEC|none] [--params FILE|none]\n"
         "                        [--timing-log DIR] [--name NAME] [--cpu-cap PCT] [--rate HZ] [--quiet]\n"
         "  -i, --instance N      PX4 instance: sysid N+1, ports 4560+N, 18570+N, 14580+N (default 0)\n"
         "  --sysid ID            MAVLink system id (default N+1)\n"
         "  --airframe AF         the autopilot's airframe, as PX4's SYS_AUTOSTART: an id (4001 x500,\n"
         "                        10016 iris, 6001 hexa), a name, or a YAML file (default x500); the\n"
         "                        airframe files are the autopilot's own (share/hilsim/airframes), not\n"
         "                        the simulator's models. --model is an older name for it\n"
         "  --hil SPEC            simulator link (default tcp:127.0.0.1:4560+N); udp-server:127.0.0.1:4560+N\n"
         "                        for a simulator that sends first (PX4's -u, hilsim's px4-sitl-udp)\n"
         "  --hitl SPEC           a board's serial link to the simulator, e.g. serial:/dev/ttyACM0:921600;\n"
         "                        selects --mode hitl\n"
         "  --mode MODE           lockstep (default with --hil), board-driven, hitl (default with --hitl)\n"
         "  --rate HZ             control loop rate for board-driven / hitl (default 250)\n"
         "  --gcs SPEC            ground-station link (default udp:127.0.0.1:14550 from local 18570+N)\n"
         "  --gcs-local-port P    local UDP port of the GCS link (default 18570+N; 0: any)\n"
         "  --offboard SPEC       offboard/companion link (default udp:127.0.0.1:14540+N from local 14580+N)\n"
         "  --offboard-local-port P\n"
         "  --forward on|off      pass what one link brings and is not for the autopilot alone to\n"
         "                        the other links, as PX4's mavlink -f (default on): a companion\n"
         "                        reaches the ground station and the vehicle's cameras\n"
         "  --params FILE         parameter file, loaded at start and saved on change\n"
         "                        (default hilsim-autopilot-N.params; none: not kept)\n"
         "  --timing-log DIR      write DIR/board_<name>.csv (k,t_sns_ns,t_c_ns,t_cs_ns)\n"
         "  --name NAME           vehicle name in the timing log (default vehicle<N>)\n"
         "  --cpu-cap PCT         give the control loop PCT % of a CPU: hold each output back by\n"
         "                        compute_time * (100/PCT - 1), emulating a slower board\n"
         "  --list-airframes      print the airframes found (SYS_AUTOSTART, name, file) and exit\n"
         "  --parameters-md       print the parameter table (docs/autopilot-parameters.md) and exit\n"
         "  --quiet               no state-change lines on stderr\n";
}

NodeOptions parse_node_options(int argc, const char* const* argv, bool* help) {
  NodeOptions o;
  bool hitl_given = false, hil_given = false;
  if (help) *help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + ": missing value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      if (help) *help = true;
    } else if (arg == "--list-airframes") {
      o.list_airframes = true;
    } else if (arg == "--parameters-md") {
      o.parameters_md = true;
    } else if (arg == "-i" || arg == "--instance") {
      o.instance = parse_int(arg, value(), 0, 253);
    } else if (arg == "--sysid") {
      o.sysid = parse_int(arg, value(), 1, 254);
    } else if (arg == "--airframe" || arg == "--model") {
      o.model = value();
    } else if (arg == "--hil") {
      o.hil = value();
      hil_given = true;
    } else if (arg == "--hitl") {
      o.hil = value();
      hitl_given = true;
    } else if (arg == "--mode") {
      o.mode = parse_mode(value());
      o.mode_given = true;
    } else if (arg == "--rate") {
      o.rate_hz = parse_double(arg, value(), 1.0, 10000.0);
    } else if (arg == "--gcs") {
      o.gcs = value();
    } else if (arg == "--gcs-local-port") {
      o.gcs_local_port = parse_int(arg, value(), 0, 65535);
    } else if (arg == "--offboard") {
      o.offboard = value();
    } else if (arg == "--offboard-local-port") {
      o.offboard_local_port = parse_int(arg, value(), 0, 65535);
    } else if (arg == "--params") {
      o.params_path = value();
    } else if (arg == "--timing-log") {
      o.timing_dir = value();
    } else if (arg == "--name") {
      o.name = value();
    } else if (arg == "--cpu-cap") {
      o.cpu_cap_pct = parse_double(arg, value(), 0.01, 100.0);
    } else if (arg == "--forward") {
      const std::string v = value();
      if (v != "on" && v != "off") throw std::invalid_argument("--forward: expected on or off, got '" + v + "'");
      o.forward = v == "on";
    } else if (arg == "--quiet" || arg == "-q") {
      o.quiet = true;
    } else {
      throw std::invalid_argument("unknown option '" + arg + "' (see --help)");
    }
  }
  if (hil_given && hitl_given) throw std::invalid_argument("--hil and --hitl: give only one simulator link");
  if (!o.mode_given) o.mode = hitl_given ? HilMode::kHitl : HilMode::kLockstep;
  const int n = o.instance;
  if (o.hil.empty()) o.hil = "tcp:127.0.0.1:" + std::to_string(4560 + n);
  if (o.gcs.empty()) o.gcs = "udp:127.0.0.1:14550";
  if (o.gcs_local_port < 0) o.gcs_local_port = 18570 + n;
  if (o.offboard.empty()) o.offboard = "udp:127.0.0.1:" + std::to_string(14540 + n);
  if (o.offboard_local_port < 0) o.offboard_local_port = 14580 + n;
  if (o.params_path.empty()) o.params_path = "hilsim-autopilot-" + std::to_string(n) + ".params";
  if (o.name.empty()) o.name = "vehicle" + std::to_string(n);
  // the specs are checked here, so a typo fails before anything is opened
  for (const std::string* s : {&o.hil, &o.gcs, &o.offboard}) {
    if (*s != "none") (void)io::parse_endpoint_spec(*s);
  }
  if (o.hil == "none") throw std::invalid_argument("--hil: the simulator link cannot be 'none'");
  return o;
}

AutopilotNode::AutopilotNode(const NodeOptions& options)
    : options_(options),
      fc_(controller_config(options)),
      services_(fc_, services_config(options, fc_.motor_count())),
      hil_(fc_, hil_config(options, fc_.motor_count())),
      cpu_cap_(options.cpu_cap_pct),
      period_ns_(period_ns(options.rate_hz)) {
  start_ns_ = io::monotonic_now_ns();
  // parameters: file first, then save on every accepted change
  params_path_ = options_.params_path == "none" ? std::string() : options_.params_path;
  if (!params_path_.empty() && file_exists(params_path_)) {
    fc_.parameters().load_file(params_path_);
    log("parameters loaded from " + params_path_);
  }
  services_.on_parameter_changed([this](const Parameter&) { save_parameters(); });
  // ground stations time out on the wall clock, whatever the simulation's speed
  if (options_.mode == HilMode::kLockstep) {
    services_.set_peer_clock([] { return ns_to_us(io::monotonic_now_ns()); });
  }
  if (!options_.quiet) services_.set_logger([this](std::string_view line) { log(std::string(line)); });
  if (!options_.timing_dir.empty()) {
    probe_ = std::make_unique<TimingProbe>(TimingProbe::csv_path(options_.timing_dir, options_.name));
  }
  open_links();
}

AutopilotNode::~AutopilotNode() {
  if (probe_) probe_->flush();
}

std::uint64_t AutopilotNode::now_us() const {
  if (options_.mode == HilMode::kLockstep) return hil_.sim_time_us();
  return ns_to_us(io::monotonic_now_ns() - start_ns_);
}

void AutopilotNode::log(const std::string& line) const {
  if (options_.quiet) return;
  const double t_s = static_cast<double>(now_us()) * 1e-6;
  std::fprintf(stderr, "hilsim-autopilot[%d] %10.3f %s\n", options_.instance, t_s, line.c_str());
}

void AutopilotNode::save_parameters() {
  if (params_path_.empty()) return;
  try {
    fc_.parameters().save_file(params_path_);
  } catch (const std::exception& e) {
    log(std::string("parameters not saved: ") + e.what());
  }
}

void AutopilotNode::open_links() {
  // the simulator link: a router may bring ground stations over it as well
  const LinkProfile hil_profile = options_.mode == HilMode::kHitl ? LinkProfile::kGcs : LinkProfile::kSimulator;
  // each link: an endpoint read as MAVLink frames (router/mavlink_endpoint.h)
  auto open_link = [this](LinkIo& l, const char* name, LinkProfile profile, const std::string& spec, int local_port) {
    l.name = name;
    l.service_link = services_.add_link(name, profile);
    l.link = std::make_unique<router::MavlinkEndpoint>(
        reactor_, open_endpoint(reactor_, name, spec, local_port),
        [this, &l](const mavlink::Frame& f, TimeNs t_rx_ns) { on_frame(l, f, t_rx_ns); });
    l.link->set_after_read([this] { flush_all(); });  // what a read's frames queued goes out together
    log("link " + l.name + ": " + l.link->endpoint().description());
  };
  open_link(hil_io_, "hil", hil_profile, options_.hil, -1);
  if (options_.gcs != "none") open_link(gcs_io_, "gcs", LinkProfile::kGcs, options_.gcs, options_.gcs_local_port);
  if (options_.offboard != "none")
    open_link(offboard_io_, "offboard", LinkProfile::kOnboard, options_.offboard, options_.offboard_local_port);
  hil_io_.link->set_link_handler([this](io::Endpoint&, io::LinkEvent event) {
    if (event == io::LinkEvent::kUp) {
      log("simulator link up");
      hil_.on_connect(services_.outbox(hil_io_.service_link));
      flush(hil_io_);
    } else {
      log("simulator link down");
    }
  });
  // links that are up from the start (UDP, serial) never report kUp
  if (hil_io_.link->endpoint().connected()) {
    hil_.on_connect(services_.outbox(hil_io_.service_link));
    flush(hil_io_);
  }
  if (options_.mode != HilMode::kLockstep) reactor_.add_timer(period_ns_, [this] { timer_tick(); });
}

void AutopilotNode::on_frame(LinkIo& link, const mavlink::Frame& frame, TimeNs t_rx_ns) {
  if (&link == &hil_io_) {
    on_hil_frame(frame, t_rx_ns);
  } else {
    services_.handle(link.service_link, frame, now_us());
    forward(link, frame);
  }
}

void AutopilotNode::forward(const LinkIo& from, const mavlink::Frame& frame) {
  if (!options_.forward || !should_forward(frame, services_.identity())) return;
  for (LinkIo* to : {&hil_io_, &gcs_io_, &offboard_io_}) {
    if (to == &from || !to->link) continue;
    to->link->send(frame);
    ++forwarded_;
  }
}

void AutopilotNode::on_hil_frame(const mavlink::Frame& frame, TimeNs t_rx_ns) {
  const TimeNs t_start_ns = probe_ ? probe_->now_ns() : io::monotonic_now_ns();
  const HilLink::Consumed c = hil_.consume(frame, now_us());
  if (!c.hil) {
    services_.handle(hil_io_.service_link, frame, now_us());
    forward(hil_io_, frame);
    return;
  }
  if (frame.msgid == mavlink::HilGps::kId && hil_.last_gps()) services_.on_gps_sample(*hil_.last_gps());
  if (!c.imu) return;
  last_sensor_rx_ns_ = t_rx_ns;
  have_imu_ = true;
  fresh_sensor_ = true;
  if (options_.mode == HilMode::kLockstep) control_cycle(c.sensor_time_us, t_rx_ns, t_start_ns);
}

void AutopilotNode::control_cycle(std::uint64_t t_us, TimeNs t_sns_ns, TimeNs t_start_ns) {
  auto clock = [this] { return probe_ ? probe_->now_ns() : io::monotonic_now_ns(); };
  // compute (and, capped, take as long as the slower board would)
  const std::array<double, 16>& outputs = have_imu_ ? fc_.update(t_us) : zero_outputs_;
  TimeNs t_c_ns = clock();
  if (cpu_cap_.enabled()) {
    const TimeNs compute_ns = t_c_ns - t_start_ns;
    if (options_.mode != HilMode::kLockstep && cpu_cap_.overruns(compute_ns, period_ns_)) ++overruns_;
    cpu_cap_.wait_until(t_c_ns + cpu_cap_.extra_ns(compute_ns));
    t_c_ns = clock();
  }
  // the actuators first, then everything else
  hil_.send_actuators(t_us, outputs, services_.outbox(hil_io_.service_link));
  flush(hil_io_);
  const TimeNs t_cs_ns = clock();
  // one timing row per cycle that used a new sensor message (on a timer, some do not)
  if (probe_ && fresh_sensor_) probe_->record(t_sns_ns, t_c_ns, t_cs_ns);
  fresh_sensor_ = false;
  services_.update(t_us);
  log_state_changes();
}

void AutopilotNode::timer_tick() {
  const TimeNs t_start_ns = probe_ ? probe_->now_ns() : io::monotonic_now_ns();
  control_cycle(now_us(), last_sensor_rx_ns_, t_start_ns);
  flush_all();
}

void AutopilotNode::flush(LinkIo& link) {
  if (!link.link) return;
  LinkOutbox& out = services_.outbox(link.service_link);
  for (const mavlink::Frame& f : out.frames()) link.link->send(f);
  out.clear();
}

void AutopilotNode::flush_all() {
  flush(hil_io_);
  flush(gcs_io_);
  flush(offboard_io_);
}

void AutopilotNode::log_state_changes() {
  for (const Event& e : services_.last_events()) {
    if (!e.text.empty()) log(e.text);
  }
  if (options_.quiet) return;
  const Status& s = fc_.status();
  if (!logged_once_ || s.armed != last_armed_) log(s.armed ? "armed" : "disarmed");
  if (!logged_once_ || s.mode != last_mode_) log(std::string("mode ") + to_string(s.mode));
  if (!logged_once_ || s.landed != last_landed_) log(std::string("landed state: ") + landed_name(s.landed));
  if (s.home_set && !last_home_) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "home set: %.7f %.7f %.2f m", s.home_lat_deg, s.home_lon_deg, s.home_alt_msl_m);
    log(buf);
  }
  logged_once_ = true;
  last_armed_ = s.armed;
  last_mode_ = s.mode;
  last_landed_ = s.landed;
  last_home_ = s.home_set;
}

int AutopilotNode::run() {
  log(std::string("running: ") + to_string(options_.mode) + ", sysid " + std::to_string(services_.identity().sysid) +
      ", " + std::to_string(fc_.motor_count()) + " motors (" + options_.model + ")");
  reactor_.run();
  if (probe_) probe_->flush();
  const HilLink::Counters& h = hil_.counters();
  log("stopped: " + std::to_string(h.hil_sensor) + " HIL_SENSOR, " + std::to_string(h.actuators_sent) +
      " HIL_ACTUATOR_CONTROLS, " + std::to_string(forwarded_) + " frames forwarded" +
      (overruns_ > 0 ? ", " + std::to_string(overruns_) + " capped cycles overran" : "") + ", " +
      std::to_string(reactor_.timer_overruns()) + " timer overruns");
  return 0;
}

}  // namespace hilsim::autopilot
