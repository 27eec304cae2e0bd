# The shipped default scenario is built into the program, so `wmsim run` works from any folder.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/thesis.yaml WMSIM_THESIS_YAML)
configure_file(thesis_yaml.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/thesis_yaml.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS thesis.yaml)

add_library(wmsim_scenarios scenario_io.cpp ${CMAKE_CURRENT_BINARY_DIR}/thesis_yaml.cpp)
target_link_libraries(wmsim_scenarios PUBLIC wmsim_model PRIVATE yaml-cpp)
