# A wmsim plugin: copy this folder to start your own.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/wmsim/is/installed && cmake --build build
#   wmsim run --plugin build/libball_ekf.so --variant EKF
cmake_minimum_required(VERSION 3.25)
project(ball_ekf_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(wmsim REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # this plugin's own choice of linear algebra

# MODULE: a library wmsim loads with dlopen. wmsim::interface is the public headers only: a plugin
# links nothing of wmsim, so it never carries a second copy of it.
add_library(ball_ekf MODULE ball_ekf.cpp)
target_link_libraries(ball_ekf PRIVATE wmsim::interface Eigen3::Eigen)
