cmake_minimum_required(VERSION 3.25)
project(wmsim VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the hot loops must be optimised (-O2 or more).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Release is -O2 with NDEBUG: the internal invariants (WMSIM_ASSERT, base/assert.hpp) and Eigen's
# own asserts are compiled out of the hot paths; Debug and the sanitizer build (WMSIM_SANITIZE)
# check them. Bad input is checked in every build (InputError), never by an assert.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(WMSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WMSIM_WERROR "Treat warnings as errors" OFF)
option(WMSIM_BUILD_BENCH "Build the benchmarks" ON)
option(WMSIM_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
# The heavy parts, each optional: the estimators, the run, sweeps and reports build without them.
# OFF, the command that needs one says so and exits 1; the tests need all three.
option(WMSIM_PYTHON "Python: world-model plugins in Python (embedded CPython) and import wmsim" ON)
option(WMSIM_RENDER "The OSMesa renderer behind wmsim render (the no-op backend always builds)" ON)
option(WMSIM_MCAP "The MCAP export behind wmsim export (zstd, zlib)" ON)
option(WMSIM_NS3 "network.model ns3: the WiFi co-simulated by ns-3 (libns3-dev 3.37)" ON)

# One interface target carries the project-wide compile options. The warnings are the project's
# own (BUILD_INTERFACE): a plugin built against the installed package keeps its own; what it gets
# is what a result depends on.
add_library(wmsim_options INTERFACE)
target_compile_options(wmsim_options INTERFACE $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic>
  # Identical floating point on every build: no fused multiply-add contraction.
  -ffp-contract=off)
target_include_directories(wmsim_options INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/wmsim>)
if(WMSIM_WERROR)
  target_compile_options(wmsim_options INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()
if(WMSIM_FUZZ)
  # Coverage instrumentation for everything; the harnesses link libFuzzer's main.
  target_compile_options(wmsim_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(wmsim_options INTERFACE -fsanitize=address,undefined)
endif()
if(WMSIM_SANITIZE)
  target_compile_options(wmsim_options INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined>)
  # The sanitizer build checks the internal invariants too (base/assert.hpp).
  target_compile_definitions(wmsim_options INTERFACE $<BUILD_INTERFACE:WMSIM_ASSERTS>)
  target_link_options(wmsim_options INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined>)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(box2d REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED CONFIG)
if(WMSIM_NS3)
  list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
  find_package(ns3 3.37 MODULE REQUIRED)  # cmake/Findns3.cmake
endif()
# Python plugins run in an embedded CPython: Debian's, whose numpy the scripts install (not a
# pyenv or virtualenv interpreter that comes first on PATH).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
if(WMSIM_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development)
  find_package(pybind11 2.10 REQUIRED CONFIG)
  # Where `cmake --install` puts the module (below); comms/ looks for ns-3's module from there.
  set(WMSIM_PYTHON_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
if(BUILD_TESTING AND CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR AND NOT (WMSIM_PYTHON AND WMSIM_RENDER AND WMSIM_MCAP))
  message(FATAL_ERROR "the tests need every part (WMSIM_PYTHON, WMSIM_RENDER, WMSIM_MCAP ON); "
                      "configure a build without one with -DBUILD_TESTING=OFF")
endif()  # Boost.Math, header-only: the incomplete gamma and binomial distributions

# Every library is position-independent: the wmsim Python module and plugins link them into
# shared objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Layers, in dependency order: each may use only those listed before it.
set(WMSIM_LAYERS base model scenarios physics sensors comms estimators eval study replay render export sim)
foreach(layer IN LISTS WMSIM_LAYERS)
  if(layer STREQUAL "export" AND NOT WMSIM_MCAP)
    continue()
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

if(WMSIM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(WMSIM_PYTHON)
  add_subdirectory(python)
endif()

# `cmake --install build --prefix P`: the program, the public headers (wmsim/, all a plugin sees)
# and a CMake package: find_package(wmsim) gives wmsim::interface, those headers and nothing to
# link (examples/cpp-plugin). A plugin never carries a copy of wmsim: what it uses of the
# built-ins, wmsim builds for it (wmsim/world_model.hpp). The libraries are position-independent
# for the Python module, a shared library that takes them in.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(wmsim_base wmsim_model wmsim_estimators PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(wmsim_interface INTERFACE)
target_include_directories(wmsim_interface INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wmsim_interface INTERFACE cxx_std_20)
set_target_properties(wmsim_interface PROPERTIES EXPORT_NAME interface)
install(TARGETS wmsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# network.model ns3: ns-3's module, which the program loads from BINDIR/../LIBDIR/wmsim
# (comms/ns3_module.hpp).
if(WMSIM_NS3)
  install(TARGETS wmsim_ns3 LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/wmsim)
endif()
install(TARGETS wmsim_interface EXPORT wmsimTargets)
install(DIRECTORY wmsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(EXPORT wmsimTargets NAMESPACE wmsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wmsim)
# `import wmsim` where Debian's python3 looks (PREFIX/lib/python3.11/dist-packages: on its path
# for the prefix /usr/local; for another prefix, PYTHONPATH=PREFIX/lib/python3.11/dist-packages),
# the shipped scenarios and the examples (PREFIX/share/wmsim).
if(WMSIM_PYTHON)
  install(TARGETS wmsim_python LIBRARY DESTINATION ${WMSIM_PYTHON_DIR})
endif()
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wmsim/scenarios FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wmsim/examples PATTERN "build" EXCLUDE)
configure_package_config_file(cmake/wmsimConfig.cmake.in ${PROJECT_BINARY_DIR}/wmsimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wmsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wmsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wmsimConfig.cmake ${PROJECT_BINARY_DIR}/wmsimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wmsim)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  if(WMSIM_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()
