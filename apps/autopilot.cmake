# hilsim-autopilot: the reference autopilot program (thin main over
# hilsim::autopilot_node, src/autopilot/autopilot_node.h)
if(TARGET hilsim_autopilot_node)
  add_executable(hilsim-autopilot hilsim_autopilot.cpp)
  target_link_libraries(hilsim-autopilot PRIVATE hilsim::autopilot_node hilsim::io hilsim_warnings)
  set_target_properties(hilsim-autopilot PROPERTIES ENABLE_EXPORTS ON)
endif()
