// hilsim-companion: the case study's companion computer (paper §6) — the
// camera's frames in, the pad found, the vehicle guided onto it over its
// MAVLink onboard link. See src/companion/companion_node.h and
// docs/case-study.md. Stops on SIGINT / SIGTERM with a summary line.
#include <cstdio>
#include <cstring>
#include <exception>

#include "companion/companion_node.h"
#include "io/crash_report.h"

int main(int argc, char** argv) {
  hilsim::io::install_crash_report("hilsim-companion");
  using namespace hilsim::companion;
  CompanionOptions options;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::fputs(companion_usage(), stdout);
      return 0;
    }
  }
  try {
    options = parse_companion_options(argc - 1, argv + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim-companion: %s\n%s", e.what(), companion_usage());
    return 2;
  }
  try {
    return run_companion(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hilsim-companion: %s\n", e.what());
    return 1;
  }
}
