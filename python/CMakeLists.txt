# `import wmsim` (PYTHONPATH=build/python): runs and sweeps from Python.
pybind11_add_module(wmsim_python MODULE NO_EXTRAS wmsim_module.cpp)
target_link_libraries(wmsim_python PRIVATE wmsim_python_plugins wmsim_sim)
set_target_properties(wmsim_python PROPERTIES OUTPUT_NAME wmsim LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
