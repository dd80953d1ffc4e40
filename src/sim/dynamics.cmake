# Vehicle dynamics half of the Simulation Engine (included by CMakeLists.txt):
# rigid body, multirotor, rover, ground contact, presets, C model plug-ins.
list(APPEND SIM_SOURCES
  world_query.cpp
  rigid_body.cpp
  ground_contact.cpp
  multirotor.cpp
  rover.cpp
  c_model.cpp
  model_preset.cpp
  collision_shape.cpp)
list(APPEND SIM_TESTS
  test/dynamics_model_test.cpp
  test/rigid_body_test.cpp
  test/ground_contact_test.cpp
  test/multirotor_test.cpp
  test/rover_test.cpp
  test/model_preset_test.cpp
  test/c_model_test.cpp
  test/collision_shape_test.cpp)
# models/CMakeLists.txt gives sim_test the path of the example C model
