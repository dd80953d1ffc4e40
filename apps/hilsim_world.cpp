// hilsim-world: the synthetic world as its own process (runtime/world_command.h)
#include "io/crash_report.h"
#include "runtime/world_command.h"

int main(int argc, char** argv) {
  hilsim::io::install_crash_report("hilsim-world");
  return hilsim::runtime::world_command(argc - 1, argv + 1);
}
