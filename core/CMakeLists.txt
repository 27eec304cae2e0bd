add_library(wmsim_core assert.cpp rng.cpp reflect.cpp csv.cpp files.cpp process.cpp variants.cpp)
target_link_libraries(wmsim_core PUBLIC wmsim_options)
