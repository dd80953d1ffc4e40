# Cameras: the synthetic world rendered offscreen with MuJoCo in an EGL
# OpenGL context (surfaceless Mesa on CPU, a GPU where there is one).
find_library(HILSIM_EGL_LIBRARY NAMES EGL REQUIRED)
find_library(HILSIM_GL_LIBRARY NAMES GL OpenGL REQUIRED)
hilsim_library(render
  SOURCES camera_model.cpp lens.cpp lighting.cpp renderer.cpp
  DEPS hilsim::world hilsim::sim hilsim::math hilsim::common
  PRIVATE_DEPS hilsim_mujoco hilsim_opencv ${HILSIM_OPENCV_CALIB3D} ${HILSIM_EGL_LIBRARY} ${HILSIM_GL_LIBRARY})
hilsim_tests(render
  SOURCES test/camera_model_test.cpp test/lens_test.cpp test/lighting_test.cpp test/renderer_test.cpp
  DEPS hilsim::render hilsim_opencv ${HILSIM_OPENCV_CALIB3D})
