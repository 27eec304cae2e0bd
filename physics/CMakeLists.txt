add_library(wmsim_physics world.cpp)
target_link_libraries(wmsim_physics PUBLIC wmsim_core PRIVATE box2d::box2d)
