cmake_minimum_required(VERSION 3.25)
project(hilsim VERSION 0.1.0 LANGUAGES C CXX)

# hilsim: hardware/software-in-the-loop simulation of vehicle fleets.
# Layers point one way: common <- math <- geo <- sim <- (world, autopilot);
# mavlink and io know nothing of each other; router joins them; apps are thin.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()

option(HILSIM_WERROR "treat warnings as errors (CI)" OFF)
set(HILSIM_SANITIZE "" CACHE STRING "sanitizers: empty, address (ASan+UBSan) or thread")
option(HILSIM_BUILD_TESTS "build unit tests" ON)
option(HILSIM_BUILD_BENCH "build benchmarks" ON)
option(HILSIM_BUILD_FUZZ "build libFuzzer targets (clang only)" OFF)

include(cmake/HilsimHelpers.cmake)
include(cmake/HilsimOpenCV.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Debian ships only a find-module for GeographicLib; wrap it in a target
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
  target_include_directories(GeographicLib::GeographicLib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(GeographicLib::GeographicLib INTERFACE ${GeographicLib_LIBRARIES})
endif()
find_package(Threads REQUIRED)
# Debian's python3 carries python3-matplotlib (timing figures); prefer it
find_program(HILSIM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT HILSIM_PYTHON)
  find_program(HILSIM_PYTHON NAMES python3 REQUIRED)
endif()
if(HILSIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
if(HILSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# the build tree mirrors the install prefix: build/share/hilsim/<kind> links
# to the source tree's data, so programs in build/apps find it as they find
# <prefix>/share/hilsim when installed (common/data_dirs.h)
set(HILSIM_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/share/hilsim)
file(MAKE_DIRECTORY ${HILSIM_BUILD_DATA_DIR})
foreach(link presets=models/presets airframes=airframes scenarios=scenarios tools=tools worlds=worlds)
  string(REPLACE "=" ";" pair ${link})
  list(GET pair 0 kind)
  list(GET pair 1 source)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${source} ${HILSIM_BUILD_DATA_DIR}/${kind} SYMBOLIC)
endforeach()

# libraries in layer order; a folder joins the build once it has a CMakeLists.txt
# (HILSIM_SKIP leaves folders out, e.g. one under construction)
set(HILSIM_SKIP "" CACHE STRING "semicolon-separated src/ folders to leave out of the build")
foreach(lib common math geo sim mavlink io router world render camera_client runtime autopilot companion web)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${lib}/CMakeLists.txt AND NOT lib IN_LIST HILSIM_SKIP)
    add_subdirectory(src/${lib})
  endif()
endforeach()
foreach(dir models apps bench tools scenarios)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# cmake --install BUILD --prefix PREFIX: programs in bin/, the C model
# plug-in header in include/hilsim/, the example plug-in in lib/hilsim/,
# shipped data in share/hilsim/ (found at run time relative to bin/, see
# src/common/data_dirs.h), docs in share/doc/hilsim/
include(GNUInstallDirs)
install(TARGETS hilsim hilsim-world hilsim-camera hilsim-companion hilsim-model hilsim-autopilot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES src/sim/model_plugin.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hilsim/sim)
# lib/hilsim, not the multiarch libdir: the programs allow plug-ins from <prefix>/lib/hilsim (common/data_dirs.h)
install(TARGETS hilsim_c_quadrotor LIBRARY DESTINATION lib/hilsim)
install(DIRECTORY models/presets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hilsim/presets FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY airframes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hilsim/airframes FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hilsim/scenarios FILES_MATCHING PATTERN "*.yaml" PATTERN "*.env" PATTERN "*.plan" PATTERN "*.parm")
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hilsim/worlds FILES_MATCHING PATTERN "*.xml" PATTERN "*.png" PATTERN "*.obj" PATTERN "*.stl")
install(FILES tools/plot_model_run.py DESTINATION ${CMAKE_INSTALL_DATADIR}/hilsim/tools)
install(FILES tools/report/hilsim_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/hilsim/tools/report)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# the library graph as built, for the layering check (tools/check_layers.py)
cmake_language(DEFER CALL hilsim_write_layers)
if(HILSIM_BUILD_TESTS)
  add_test(NAME layers.match_docs
           COMMAND ${HILSIM_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_layers.py
                   ${PROJECT_BINARY_DIR}/layers.txt ${PROJECT_SOURCE_DIR}/docs/architecture.md)
  add_test(NAME layers.include_across_fails
           COMMAND ${PROJECT_SOURCE_DIR}/tools/check_include_roots.sh ${CMAKE_CXX_COMPILER} ${PROJECT_BINARY_DIR})
  set_tests_properties(layers.match_docs layers.include_across_fails PROPERTIES LABELS layers)
  add_test(NAME docs.autopilot_parameters
           COMMAND ${PROJECT_SOURCE_DIR}/tools/check_parameters_doc.sh $<TARGET_FILE:hilsim-autopilot>
                   ${PROJECT_SOURCE_DIR}/docs/autopilot-parameters.md)
  set_tests_properties(docs.autopilot_parameters PROPERTIES LABELS docs)
  add_test(NAME format.clang_format COMMAND ${PROJECT_SOURCE_DIR}/tools/check_format.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(format.clang_format PROPERTIES LABELS format TIMEOUT 120)
  add_test(NAME install.runs_from_a_moved_prefix
           COMMAND ${PROJECT_SOURCE_DIR}/tools/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.runs_from_a_moved_prefix PROPERTIES LABELS install TIMEOUT 120)
endif()
