# Exports of a recorded run to other tools' formats: MCAP for Foxglove and the ROS tools.
find_package(ZLIB REQUIRED)
add_library(wmsim_export mcap_writer.cpp)
target_link_libraries(wmsim_export PUBLIC wmsim_core PRIVATE ZLIB::ZLIB)
