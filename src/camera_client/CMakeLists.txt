# The companion computer's side of the cameras: the frame format, the
# shared-memory ring and UDP frames (docs/protocols/camera.md). It needs
# nothing of the simulator, so a companion program links it alone.
hilsim_library(camera_client
  SOURCES frame_format.cpp shm_ring.cpp udp_frames.cpp
  DEPS hilsim::common
  PRIVATE_DEPS rt)
hilsim_tests(camera_client
  SOURCES test/camera_client_test.cpp
  DEPS hilsim::camera_client)
# libFuzzer target, clang only: cmake --preset fuzz (docs/protocols/camera.md)
if(HILSIM_BUILD_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    target_compile_options(hilsim_camera_client PRIVATE -fsanitize=fuzzer-no-link)
    add_executable(camera_udp_fuzz fuzz/udp_frames_fuzz.cpp)
    target_compile_options(camera_udp_fuzz PRIVATE -fsanitize=fuzzer,address)
    target_link_options(camera_udp_fuzz PRIVATE -fsanitize=fuzzer,address)
    target_link_libraries(camera_udp_fuzz PRIVATE hilsim::camera_client hilsim_warnings)
  else()
    message(STATUS "camera_client: HILSIM_BUILD_FUZZ needs clang; skipping camera_udp_fuzz")
  endif()
endif()
