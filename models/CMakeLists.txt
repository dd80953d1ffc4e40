# Vehicle models shipped with hilsim: YAML presets (presets/, found by
# load_model through data_dirs("presets")) and an example model compiled from C
# as a shared library implementing src/sim/model_plugin.h.
function(hilsim_c_model target)
  add_library(${target} SHARED c_quadrotor/quadrotor_model.c)
  # only the plug-in header: the sim library's include root, not the library
  target_include_directories(${target} PRIVATE ${PROJECT_BINARY_DIR}/include/sim)
  target_link_libraries(${target} PRIVATE hilsim_warnings m)
  # the build tree mirrors the install prefix: <prefix>/lib/hilsim is where plug-ins may load from
  set_target_properties(${target} PROPERTIES C_VISIBILITY_PRESET hidden C_STANDARD 11 C_EXTENSIONS OFF
                                             LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/hilsim)
endfunction()

hilsim_c_model(hilsim_c_quadrotor)

# the sim tests load the example model by path, and a copy with a wrong ABI version
if(TARGET sim_test)
  hilsim_c_model(hilsim_c_quadrotor_bad_abi)
  target_compile_definitions(hilsim_c_quadrotor_bad_abi PRIVATE QUAD_REPORTED_ABI_VERSION=99u)
  add_dependencies(sim_test hilsim_c_quadrotor hilsim_c_quadrotor_bad_abi)
  target_compile_definitions(sim_test PRIVATE
    HILSIM_C_QUADROTOR_SO="$<TARGET_FILE:hilsim_c_quadrotor>"
    HILSIM_C_QUADROTOR_BAD_ABI_SO="$<TARGET_FILE:hilsim_c_quadrotor_bad_abi>")
endif()
