# The application layer: the only place that wires every component together.
add_library(wmsim_sim run.cpp recorder.cpp memory.cpp plugins.cpp sweep_runner.cpp slurm.cpp cli.cpp)
target_link_libraries(wmsim_sim PUBLIC wmsim_core wmsim_scenarios wmsim_physics wmsim_sensors wmsim_comms wmsim_estimators wmsim_eval wmsim_render wmsim_export)

# Python world models: the bridge, for the program (which embeds CPython) and the wmsim Python
# module (which runs inside one); headers only here, the Python library comes with each.
add_library(wmsim_python_plugins python_plugins.cpp)
target_link_libraries(wmsim_python_plugins PUBLIC wmsim_sim PRIVATE pybind11::headers)
target_include_directories(wmsim_python_plugins PRIVATE ${Python_INCLUDE_DIRS})

add_executable(wmsim main.cpp)
target_link_libraries(wmsim PRIVATE wmsim_sim wmsim_python_plugins pybind11::embed)
