add_library(wmsim_sensors sensors.cpp)
target_link_libraries(wmsim_sensors PUBLIC wmsim_core wmsim_physics)
