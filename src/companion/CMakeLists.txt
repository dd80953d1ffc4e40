# The companion computer's vision (paper §6): what a user's companion program
# runs on the camera frames. Only OpenCV's core and imgproc.
find_path(HILSIM_OPENCV_INCLUDE opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(HILSIM_OPENCV_CORE NAMES opencv_core REQUIRED)
find_library(HILSIM_OPENCV_IMGPROC NAMES opencv_imgproc REQUIRED)
add_library(hilsim_opencv INTERFACE)
target_include_directories(hilsim_opencv SYSTEM INTERFACE ${HILSIM_OPENCV_INCLUDE})
target_link_libraries(hilsim_opencv INTERFACE ${HILSIM_OPENCV_IMGPROC} ${HILSIM_OPENCV_CORE})
hilsim_library(companion
  SOURCES pad_detector.cpp
  DEPS hilsim::common
  PRIVATE_DEPS hilsim_opencv)
if(TARGET hilsim_render)
  # the detector on frames the simulator renders
  hilsim_tests(companion
    SOURCES test/pad_detector_test.cpp
    DEPS hilsim::companion hilsim::render)
endif()
