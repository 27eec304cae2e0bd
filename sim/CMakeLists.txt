# The application layer: the only place that wires every component together.

# The build's identity (sim/build_info.hpp), written at every build: the build id hashes the
# sources of every layer a run executes, and the versions of the libraries that compute a run's
# numbers (the physics, the linear algebra, the WiFi), so a run made by other code is told apart
# (provenance).
if(WMSIM_NS3)
  set(_ns3 "ns-3 ${ns3_VERSION}")
else()
  set(_ns3 "ns-3 off")
endif()
set(WMSIM_RESULT_LIBRARIES "Box2D ${box2d_VERSION}, Eigen ${Eigen3_VERSION}, ${_ns3}")
set(WMSIM_BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(wmsim_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${WMSIM_BUILD_INFO_CPP}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          "-DLIBRARIES=${WMSIM_RESULT_LIBRARIES}"
          "-DHASHED_DIRS=base;model;scenarios;physics;sensors;comms;estimators;wmsim"
          "-DHASHED_FILES=CMakeLists.txt;eval/CMakeLists.txt;eval/evaluator.cpp;eval/evaluator.hpp;eval/metrics.cpp;eval/metrics.hpp;eval/gospa.cpp;eval/gospa.hpp;eval/consistency.cpp;eval/consistency.hpp;eval/samples.cpp;eval/samples.hpp;eval/sketch.cpp;eval/sketch.hpp;eval/binary_io.hpp;eval/statistics.cpp;eval/statistics.hpp;sim/CMakeLists.txt;sim/run.cpp;sim/run.hpp;sim/recorder.cpp;sim/recorder.hpp;sim/memory.cpp;sim/memory.hpp;sim/plugins.cpp;sim/plugins.hpp;sim/python_plugins.cpp;sim/python_plugins.hpp;sim/supervisor.cpp;sim/supervisor.hpp"
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${WMSIM_BUILD_INFO_CPP}
  COMMENT "wmsim build id"
  VERBATIM)
add_library(wmsim_build_info STATIC ${WMSIM_BUILD_INFO_CPP})
add_dependencies(wmsim_build_info wmsim_build_info_gen)
target_link_libraries(wmsim_build_info PUBLIC wmsim_options)

find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of plugins and scenarios (provenance)
add_library(wmsim_sim run.cpp recorder.cpp memory.cpp plugins.cpp provenance.cpp supervisor.cpp sweep_plan.cpp sweep_runner.cpp slurm.cpp)
target_link_libraries(wmsim_sim PUBLIC wmsim_model wmsim_scenarios wmsim_physics wmsim_sensors wmsim_comms wmsim_estimators wmsim_eval wmsim_study wmsim_replay wmsim_build_info
  PRIVATE OpenSSL::Crypto yaml-cpp)

# Python world models: the bridge, for the program (which embeds CPython) and the wmsim Python
# module (which runs inside one); headers only here, the Python library comes with each.
if(WMSIM_PYTHON)
  add_library(wmsim_python_plugins python_plugins.cpp)
  target_link_libraries(wmsim_python_plugins PUBLIC wmsim_sim PRIVATE pybind11::headers yaml-cpp)
  target_include_directories(wmsim_python_plugins PRIVATE ${Python_INCLUDE_DIRS})
endif()

# The command line is the application, not the library: its own target, which the program (and
# the grid benchmark) link; the Python module links wmsim_sim alone.
add_library(wmsim_cli STATIC cli.cpp)
target_link_libraries(wmsim_cli PUBLIC wmsim_sim PRIVATE wmsim_render yaml-cpp)
if(WMSIM_MCAP)
  target_link_libraries(wmsim_cli PRIVATE wmsim_export)
  target_compile_definitions(wmsim_cli PRIVATE WMSIM_WITH_MCAP=1)
else()
  target_compile_definitions(wmsim_cli PRIVATE WMSIM_WITH_MCAP=0)
endif()
add_executable(wmsim main.cpp)
target_link_libraries(wmsim PRIVATE wmsim_cli)
if(WMSIM_PYTHON)
  target_link_libraries(wmsim PRIVATE wmsim_python_plugins pybind11::embed)
  target_compile_definitions(wmsim PRIVATE WMSIM_WITH_PYTHON=1)
else()
  target_compile_definitions(wmsim PRIVATE WMSIM_WITH_PYTHON=0)
endif()
