# The companion computer (paper §6): what a user's companion program runs —
# the pad detector on the camera frames (OpenCV core + imgproc, cmake/HilsimOpenCV.cmake), the pad's
# position from the autopilot's estimate, the guidance, and the MAVLink side
# (frames in, frames out: no I/O). The program's loop (sockets, the camera
# client, clocks) is its own library, hilsim::companion_node, on top.
hilsim_library(companion
  SOURCES pad_detector.cpp target_geometry.cpp landing_guidance.cpp vehicle_link.cpp
  DEPS hilsim::common hilsim::math hilsim::mavlink
  PRIVATE_DEPS hilsim_opencv)
hilsim_library(companion_node
  SOURCES companion_node.cpp
  DEPS hilsim::companion hilsim::camera_client hilsim::io hilsim::mavlink hilsim::router
  PRIVATE_DEPS hilsim_opencv ${HILSIM_OPENCV_IMGCODECS})
set(COMPANION_TESTS test/target_geometry_test.cpp test/landing_guidance_test.cpp test/vehicle_link_test.cpp
  test/companion_node_test.cpp)
if(TARGET hilsim_render)
  # the detector and the geometry on frames the simulator renders
  list(APPEND COMPANION_TESTS test/pad_detector_test.cpp)
endif()
hilsim_tests(companion
  SOURCES ${COMPANION_TESTS}
  DEPS hilsim::companion hilsim::companion_node $<$<TARGET_EXISTS:hilsim_render>:hilsim::render>)
