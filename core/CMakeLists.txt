add_library(wmsim_core rng.cpp reflect.cpp csv.cpp files.cpp)
target_link_libraries(wmsim_core PUBLIC wmsim_options)
