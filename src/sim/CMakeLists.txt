# The Simulation Engine library. Two source lists, each kept in its own file:
#   dynamics.cmake — rigid body, multirotor, rover, ground contact, presets, Vehicle, C model plug-ins
#   sensors.cmake  — atmosphere, geodesy, magnetic field, wind, sensor models
# and the Vehicle that joins them.
set(SIM_SOURCES "")
set(SIM_TESTS test/world_query_test.cpp)
include(${CMAKE_CURRENT_SOURCE_DIR}/dynamics.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sensors.cmake)
# the Vehicle joins both halves
list(APPEND SIM_SOURCES vehicle.cpp)
list(APPEND SIM_TESTS test/vehicle_test.cpp)
list(APPEND SIM_SOURCES model_run.cpp)
list(APPEND SIM_TESTS test/model_run_test.cpp)
hilsim_library(sim
  SOURCES ${SIM_SOURCES}
  DEPS hilsim::geo hilsim::math hilsim::common ${CMAKE_DL_LIBS})
hilsim_tests(sim
  SOURCES ${SIM_TESTS}
  DEPS hilsim::sim)
