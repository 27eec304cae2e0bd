add_library(wmsim_physics planner.cpp world.cpp)
target_link_libraries(wmsim_physics PUBLIC wmsim_model PRIVATE box2d::box2d)
# world.cpp replaces Box2D's profiling timer; the executable must export it for the library's
# calls to reach it.
target_link_options(wmsim_physics INTERFACE "LINKER:--export-dynamic-symbol=_ZN7b2Timer*"
                    "LINKER:--export-dynamic-symbol=_ZNK7b2Timer*")
