# The Synthetic Environment's world on MuJoCo (geometry, contacts, rays,
# world sensors); no sockets, threads or clocks (time is passed in).
# Debian's mujocoConfig.cmake names qhull headers the -dev package does not
# pull in; the library and its header are all hilsim needs
find_library(HILSIM_MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(HILSIM_MUJOCO_INCLUDE mujoco/mujoco.h REQUIRED)
add_library(hilsim_mujoco INTERFACE)
target_link_libraries(hilsim_mujoco INTERFACE ${HILSIM_MUJOCO_LIBRARY})
target_include_directories(hilsim_mujoco SYSTEM INTERFACE ${HILSIM_MUJOCO_INCLUDE})
hilsim_library(world
  SOURCES world_config.cpp world.cpp contact_reaction.cpp world_sensors.cpp protocol.cpp scene_description.cpp
  DEPS hilsim::sim hilsim::math hilsim::common
  PRIVATE_DEPS hilsim_mujoco)
hilsim_tests(world
  SOURCES test/world_test.cpp test/contact_reaction_test.cpp test/world_flight_test.cpp test/world_sensors_test.cpp test/protocol_test.cpp test/scene_description_test.cpp
  DEPS hilsim::world hilsim_mujoco)
hilsim_fuzz(world_protocol_fuzz SOURCE fuzz/protocol_fuzz.cpp LIBRARY world RUNS 200000)
