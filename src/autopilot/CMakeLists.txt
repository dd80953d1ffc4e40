# hilsim-autopilot: the reference multirotor flight software (a pure library:
# no sockets, threads or clocks; it knows its airframe files, never the
# simulator's models: it does not link hilsim::sim) and, from services.cmake, the MAVLink
# services on top of it. services.cmake appends to AUTOPILOT_SOURCES /
# AUTOPILOT_TESTS (and may add its own targets, e.g. the program, linking
# hilsim::autopilot).
set(AUTOPILOT_SOURCES
  parameters.cpp
  parameter_table.cpp
  airframe.cpp
  mixer.cpp
  estimator.cpp
  rate_control.cpp
  attitude_control.cpp
  position_control.cpp
  hover_thrust_estimator.cpp
  landing_detector.cpp
  mission_executor.cpp
  precision_landing.cpp
  flight_types.cpp
  control_cascade.cpp
  navigator.cpp
  commander.cpp
  flight_controller.cpp)
set(AUTOPILOT_TESTS
  test/parameters_test.cpp
  test/parameter_table_test.cpp
  test/airframe_test.cpp
  test/mixer_test.cpp
  test/estimator_test.cpp
  test/rate_control_test.cpp
  test/attitude_control_test.cpp
  test/position_control_test.cpp
  test/hover_thrust_estimator_test.cpp
  test/landing_detector_test.cpp
  test/mission_executor_test.cpp
  test/precision_landing_test.cpp
  test/control_cascade_test.cpp
  test/navigator_test.cpp
  test/commander_test.cpp
  test/flight_controller_test.cpp
  test/flight_test.cpp)
set(AUTOPILOT_TEST_DEPS "")
include(${CMAKE_CURRENT_SOURCE_DIR}/services.cmake)

hilsim_library(autopilot
  SOURCES ${AUTOPILOT_SOURCES}
  DEPS hilsim::geo hilsim::math hilsim::common)
hilsim_tests(autopilot
  SOURCES ${AUTOPILOT_TESTS}
  # the flight tests fly the Simulation Engine's vehicles
  DEPS hilsim::autopilot hilsim::sim ${AUTOPILOT_TEST_DEPS})
# libFuzzer target, clang only: cmake --preset fuzz; and its CI smoke run (fuzz_smoke.autopilot_inputs_fuzz)
hilsim_fuzz(autopilot_inputs_fuzz SOURCE fuzz/inputs_fuzz.cpp LIBRARY autopilot CORPUS fuzz/corpus RUNS 50000)
