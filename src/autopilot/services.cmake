# MAVLink services of hilsim-autopilot, included by CMakeLists.txt before the
# library is made.
#   - the services (HIL link, telemetry, parameter / mission / command
#     protocols) are pure logic over mavlink frames: they join hilsim_autopilot
#     and need hilsim::mavlink;
#   - the node (sockets, reactor, clocks, timing probe, CPU cap) is its own
#     library hilsim::autopilot_node on top, so hilsim_autopilot stays free of io.
list(APPEND AUTOPILOT_SOURCES
  telemetry.cpp
  parameter_protocol.cpp
  mission_protocol.cpp
  command_handler.cpp
  hil_link.cpp
  mavlink_services.cpp)
list(APPEND AUTOPILOT_TESTS
  test/telemetry_test.cpp
  test/parameter_protocol_test.cpp
  test/mission_protocol_test.cpp
  test/command_handler_test.cpp
  test/hil_link_test.cpp
  test/mavlink_services_test.cpp
  test/timing_probe_test.cpp
  test/cpu_cap_test.cpp
  test/autopilot_node_test.cpp)
list(APPEND AUTOPILOT_TEST_DEPS hilsim::autopilot_node)

# hilsim_autopilot does not exist yet: add the dependency once this directory is done
cmake_language(DEFER CALL target_link_libraries hilsim_autopilot PUBLIC hilsim::mavlink)

hilsim_library(autopilot_node
  SOURCES timing_probe.cpp cpu_cap.cpp autopilot_node.cpp
  DEPS hilsim::autopilot hilsim::router hilsim::mavlink hilsim::io)
