// hilsim-autopilot: hilsim's reference autopilot as a process, flying like
// `px4 -i N` (see src/autopilot/autopilot_node.h and docs/autopilot.md).
//   hilsim-autopilot -i 0                      lockstep SITL on tcp:127.0.0.1:4560
//   hilsim-autopilot --hitl serial:/dev/ttyACM0:921600
// Stops cleanly on SIGINT / SIGTERM (timing log flushed, exit 0).
#include <csignal>
#include <cstdio>
#include <exception>

#include "autopilot/autopilot_node.h"
#include "autopilot/parameter_table.h"
#include "io/crash_report.h"

namespace {

hilsim::autopilot::AutopilotNode* g_node = nullptr;

extern "C" void on_signal(int) {
  if (g_node != nullptr) g_node->stop();
}

}  // namespace

int main(int argc, char** argv) {
  hilsim::io::install_crash_report("hilsim-autopilot");
  hilsim::autopilot::NodeOptions options;
  try {
    bool help = false;
    options = hilsim::autopilot::parse_node_options(argc, argv, &help);
    if (help) {
      std::fputs(hilsim::autopilot::node_usage().c_str(), stdout);
      return 0;
    }
    if (options.parameters_md) {
      std::fputs(hilsim::autopilot::parameter_table_markdown().c_str(), stdout);
      return 0;
    }
    if (options.list_airframes) {
      const std::string list = hilsim::autopilot::airframe_list();
      std::fputs(list.c_str(), stdout);
      return list.empty() ? 1 : 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim-autopilot: %s\n%s", e.what(), hilsim::autopilot::node_usage().c_str());
    return 2;
  }
  try {
    hilsim::autopilot::AutopilotNode node(options);
    g_node = &node;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
    const int rc = node.run();
    g_node = nullptr;
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim-autopilot: %s\n", e.what());
    return 1;
  }
}
