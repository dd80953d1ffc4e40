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
hilsim_fuzz(camera_udp_fuzz SOURCE fuzz/udp_frames_fuzz.cpp LIBRARY camera_client CORPUS fuzz/corpus RUNS 200000)
