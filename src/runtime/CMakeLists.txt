find_package(PkgConfig REQUIRED)
pkg_check_modules(HILSIM_GST REQUIRED IMPORTED_TARGET gstreamer-1.0 gstreamer-app-1.0)
# geotagged JPEG images (EXIF GPS tags)
pkg_check_modules(HILSIM_EXIV2 REQUIRED IMPORTED_TARGET exiv2)
hilsim_library(runtime
  SOURCES scenario.cpp ardupilot_json.cpp hil_messages.cpp timing_log.cpp realtime.cpp lockstep_clock.cpp autopilot_link.cpp px4_hil_link.cpp ardupilot_link.cpp vehicle_session.cpp
          shard.cpp ground_station.cpp core.cpp px4_launcher.cpp ardupilot_launcher.cpp child_process.cpp run_command.cpp world_messages.cpp world_server.cpp remote_world.cpp world_command.cpp camera_service.cpp video_stream.cpp camera_mavlink.cpp image_capture.cpp telemetry_board.cpp fault_schedule.cpp
  DEPS hilsim::sim hilsim::world hilsim::render hilsim::camera_client hilsim::router hilsim::common Threads::Threads
  PRIVATE_DEPS PkgConfig::HILSIM_GST PkgConfig::HILSIM_EXIV2 hilsim_opencv ${HILSIM_OPENCV_IMGCODECS})
hilsim_tests(runtime
  SOURCES test/scenario_test.cpp test/ardupilot_json_test.cpp test/hil_messages_test.cpp test/timing_log_test.cpp
          test/core_test.cpp test/px4_double.cpp test/hitl_test.cpp test/ardupilot_test.cpp test/gcs_test.cpp
          test/sharded_test.cpp test/px4_launcher_test.cpp test/ardupilot_launcher_test.cpp test/world_core_test.cpp test/telemetry_board_test.cpp
          test/lockstep_clock_test.cpp test/autopilot_link_test.cpp test/ground_station_test.cpp
          test/camera_mavlink_test.cpp test/fault_schedule_test.cpp test/run_command_test.cpp
  DEPS hilsim::runtime util PkgConfig::HILSIM_GST
  TIMEOUT 300)
if(TARGET runtime_test)
  target_compile_definitions(runtime_test PRIVATE HILSIM_PYTHON_FOR_TESTS="${HILSIM_PYTHON}")
endif()
# libFuzzer target, clang only: cmake --preset fuzz; and its CI smoke run (fuzz_smoke.runtime_inputs_fuzz)
hilsim_fuzz(runtime_inputs_fuzz SOURCE fuzz/inputs_fuzz.cpp LIBRARY runtime CORPUS fuzz/corpus)
