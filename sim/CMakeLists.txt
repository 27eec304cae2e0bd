# The application layer: the only place that wires every component together.
add_library(wmsim_sim run.cpp recorder.cpp memory.cpp plugins.cpp python_plugins.cpp sweep_runner.cpp cli.cpp)
target_link_libraries(wmsim_sim PUBLIC wmsim_core wmsim_scenarios wmsim_physics wmsim_sensors wmsim_comms wmsim_estimators wmsim_eval wmsim_render
  PRIVATE pybind11::embed)

add_executable(wmsim main.cpp)
target_link_libraries(wmsim PRIVATE wmsim_sim)
