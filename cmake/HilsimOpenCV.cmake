# OpenCV from Debian (no CMake package config needed): hilsim_opencv is core +
# imgproc; imgcodecs (JPEG) and calib3d (lens models) are linked where used.
find_path(HILSIM_OPENCV_INCLUDE opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(HILSIM_OPENCV_CORE NAMES opencv_core REQUIRED)
find_library(HILSIM_OPENCV_IMGPROC NAMES opencv_imgproc REQUIRED)
find_library(HILSIM_OPENCV_IMGCODECS NAMES opencv_imgcodecs REQUIRED)
find_library(HILSIM_OPENCV_CALIB3D NAMES opencv_calib3d REQUIRED)
add_library(hilsim_opencv INTERFACE)
target_include_directories(hilsim_opencv SYSTEM INTERFACE ${HILSIM_OPENCV_INCLUDE})
target_link_libraries(hilsim_opencv INTERFACE ${HILSIM_OPENCV_IMGPROC} ${HILSIM_OPENCV_CORE})
