# Thin main()s. Each command's logic lives in a library; these only dispatch.
add_executable(hilsim hilsim_main.cpp)
target_link_libraries(hilsim PRIVATE hilsim::runtime hilsim::router hilsim_warnings)
target_compile_definitions(hilsim PRIVATE HILSIM_PYTHON="${HILSIM_PYTHON}")
add_executable(hilsim-world hilsim_world.cpp)
target_link_libraries(hilsim-world PRIVATE hilsim::runtime hilsim_warnings)
include(model.cmake)
include(autopilot.cmake)
