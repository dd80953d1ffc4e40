#pragma once
// AutopilotNode: the hilsim-autopilot program as a class — a FlightController
// with its HIL link, its MAVLink services and its sockets on one io::Reactor,
// behaving like `px4 -i N`:
//
//   sysid N+1, compid 1
//   HIL link      default tcp:127.0.0.1:4560+N (client, reconnects); udp-server:HOST:PORT
//                 when the simulator sends first (PX4 -u, hilsim's px4-sitl-udp); any
//                 io endpoint spec; or --hitl serial:DEVICE:BAUD
//   GCS link      UDP local 18570+N -> 127.0.0.1:14550 (GCS stream rates)
//   offboard link UDP local 14580+N -> 127.0.0.1:14540+N (onboard stream rates)
//   parameters    loaded from hilsim-autopilot-N.params at start (if it exists),
//                 saved there after every accepted PARAM_SET
//
// Modes (HilMode):
//   lockstep      the autopilot's clock is HIL_SENSOR.time_usec; every HIL_SENSOR
//                 with an IMU sample runs one control cycle and is answered at once
//                 with one HIL_ACTUATOR_CONTROLS of the same time_usec (lockstep flag);
//                 telemetry, timeouts and mission timers all run on that clock, so a
//                 run is deterministic and may go faster than real time
//   board-driven  its own monotonic clock and a periodic timer (--rate, 250 Hz): each
//                 tick runs a control cycle on the newest sensor data and sends
//                 HIL_ACTUATOR_CONTROLS, which is what triggers the simulator's step
//   hitl          like board-driven (a board on a serial port): sensors stamped on
//                 receipt, no lockstep flag, no ground-truth request, HIL flag in
//                 base_mode, full GCS telemetry on the serial link
//
// Timing probe (--timing-log DIR): DIR/board_<name>.csv, one row per control
// cycle that used a new HIL_SENSOR (timing_probe.h). CPU cap (--cpu-cap PCT): cpu_cap.h.
// Logs: one line per state change (link up/down, armed, mode, landed, home,
// mission progress, STATUSTEXT) on stderr, stamped with the autopilot's time.
//
// Thread safety: construct, run() and destroy on one thread; stop() from any
// thread or a signal handler.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "autopilot/cpu_cap.h"
#include "autopilot/flight_controller.h"
#include "autopilot/hil_link.h"
#include "autopilot/mavlink_services.h"
#include "autopilot/timing_probe.h"
#include "io/endpoint.h"
#include "io/reactor.h"
#include "router/mavlink_endpoint.h"

namespace hilsim::autopilot {

struct NodeOptions {
  int instance = 0;  // -i N
  int sysid = -1;  // -1: N + 1
  std::string model = "x500";  // airframe: SYS_AUTOSTART id, name or file (airframes/)
  HilMode mode = HilMode::kLockstep;
  bool mode_given = false;  // --mode given (else from --hil / --hitl)
  std::string hil;  // endpoint spec; empty: tcp:127.0.0.1:4560+N
  std::string gcs;  // empty: udp:127.0.0.1:14550; "none": no GCS link
  int gcs_local_port = -1;  // -1: 18570 + N (udp client links only)
  std::string offboard;  // empty: udp:127.0.0.1:14540+N; "none"
  int offboard_local_port = -1;  // -1: 14580 + N
  std::string params_path;  // empty: hilsim-autopilot-N.params; "none": not kept
  std::string timing_dir;  // empty: no timing log
  std::string name;  // timing-log vehicle name; empty: vehicle<N>
  double cpu_cap_pct = 100.0;
  double rate_hz = 250.0;  // control loop rate outside lockstep
  bool quiet = false;  // no state-change log lines
  bool forward = true;  // --forward on|off: forward between the links (PX4's mavlink -f)
  bool list_airframes = false;  // --list-airframes: print them and exit
  bool parameters_md = false;  // --parameters-md: print the parameter table as Markdown and exit
};

// "ID  NAME  FILE" for every airframe file in the search path, one a line;
// a bad file is listed with its error
std::string airframe_list();

// Parses the command line (argv[0] is the program). Throws
// std::invalid_argument naming the option and what is wrong with it.
// Sets *help when -h / --help was given.
NodeOptions parse_node_options(int argc, const char* const* argv, bool* help = nullptr);
std::string node_usage();

class AutopilotNode {
 public:
  // builds the controller, loads parameters and opens the links; throws
  // (std::runtime_error / io::IoError / ConfigError) with a message naming what failed
  explicit AutopilotNode(const NodeOptions& options);
  ~AutopilotNode();
  AutopilotNode(const AutopilotNode&) = delete;
  AutopilotNode& operator=(const AutopilotNode&) = delete;

  // runs until stop(); returns the process exit code
  int run();
  // async-signal-safe
  void stop() noexcept { reactor_.stop(); }

  const NodeOptions& options() const { return options_; }
  io::Reactor& reactor() { return reactor_; }
  FlightController& controller() { return fc_; }
  MavlinkServices& services() { return services_; }

  // the autopilot's clock in microseconds (lockstep: the simulator's time)
  std::uint64_t now_us() const;

 private:
  struct LinkIo {
    std::unique_ptr<router::MavlinkEndpoint> link;
    int service_link = -1;
    std::string name;
  };

  void open_links();
  void on_frame(LinkIo& link, const mavlink::Frame& frame, TimeNs t_rx_ns);
  void on_hil_frame(const mavlink::Frame& frame, TimeNs t_rx_ns);
  void forward(const LinkIo& from, const mavlink::Frame& frame);
  void control_cycle(std::uint64_t t_us, TimeNs t_sns_ns, TimeNs t_start_ns);
  void timer_tick();
  void flush(LinkIo& link);
  void flush_all();
  void log_state_changes();
  void log(const std::string& line) const;
  void save_parameters();

  NodeOptions options_;
  io::Reactor reactor_;
  FlightController fc_;
  MavlinkServices services_;
  HilLink hil_;
  CpuCap cpu_cap_;
  std::unique_ptr<TimingProbe> probe_;
  std::string params_path_;
  TimeNs start_ns_ = 0;
  TimeNs period_ns_ = 0;
  std::uint64_t forwarded_ = 0;

  LinkIo hil_io_;
  LinkIo gcs_io_;
  LinkIo offboard_io_;

  // timer modes: the newest HIL_SENSOR's receipt time; whether an IMU sample came
  TimeNs last_sensor_rx_ns_ = 0;
  bool have_imu_ = false;
  bool fresh_sensor_ = false;  // an IMU sample came since the last control cycle
  std::array<double, 16> zero_outputs_{};

  // last logged state
  bool logged_once_ = false;
  bool last_armed_ = false;
  FlightMode last_mode_ = FlightMode::kHold;
  LandedState last_landed_ = LandedState::kUndefined;
  bool last_home_ = false;
  std::uint64_t overruns_ = 0;
};

}  // namespace hilsim::autopilot
