# Exports of a recorded run to other tools' formats: MCAP, for Foxglove and any MCAP reader.
find_package(ZLIB REQUIRED)
find_package(zstd REQUIRED CONFIG)  # Debian's libzstd-dev: chunk compression

# Foxglove's JSON schemas, embedded so the program carries them.
foreach(name SceneUpdate FrameTransform PoseInFrame PosesInFrame)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schemas/foxglove.${name}.json WMSIM_SCHEMA_${name})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS schemas/foxglove.${name}.json)
endforeach()
configure_file(schemas.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/schemas.cpp @ONLY)

add_library(wmsim_export mcap_writer.cpp mcap_export.cpp ${CMAKE_CURRENT_BINARY_DIR}/schemas.cpp)
target_link_libraries(wmsim_export PUBLIC wmsim_model PRIVATE wmsim_scenarios wmsim_eval wmsim_replay ZLIB::ZLIB zstd::libzstd_shared)
