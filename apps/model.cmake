# hilsim-model: open-loop runs of a vehicle preset written as CSV; the logic
# is in the sim library (src/sim/model_run.h), the figure in tools/plot_model_run.py.
add_executable(hilsim-model hilsim_model.cpp)
target_link_libraries(hilsim-model PRIVATE hilsim::sim hilsim_warnings)
target_compile_definitions(hilsim-model PRIVATE HILSIM_PYTHON="${HILSIM_PYTHON}")
