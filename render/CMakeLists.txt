# The replay renderer: OSMesa (software OpenGL), FreeType text, libpng frames, ffmpeg videos.
find_package(Freetype REQUIRED)
find_package(PNG REQUIRED)
if(WMSIM_RENDER)
  find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
  find_library(OSMESA_LIBRARY NAMES OSMesa osmesa)
  if(NOT OSMESA_INCLUDE_DIR OR NOT OSMESA_LIBRARY)
    message(FATAL_ERROR "OSMesa not found: install libosmesa6-dev (the off-screen renderer needs it), or configure "
                        "with -DWMSIM_RENDER=OFF")
  endif()
endif()

add_library(wmsim_render
  atlas.cpp
  mesh.cpp
  null_backend.cpp
  png.cpp
  render_run.cpp
  scene.cpp
  video.cpp
  yuv.cpp)
target_link_libraries(wmsim_render PUBLIC wmsim_replay PRIVATE Freetype::Freetype PNG::PNG ${CMAKE_DL_LIBS})
if(WMSIM_RENDER)
  # OSMesa is opened at run time, by the first OsmesaBackend (see osmesa_backend.cpp), under its
  # soname (libOSMesa.so.8 from libOSMesa.so.8.0.0) or else the path found here.
  target_sources(wmsim_render PRIVATE osmesa_backend.cpp)
  file(REAL_PATH "${OSMESA_LIBRARY}" osmesa_real)
  get_filename_component(osmesa_file "${osmesa_real}" NAME)
  string(REGEX REPLACE "^(.*\\.so\\.[0-9]+).*$" "\\1" osmesa_soname "${osmesa_file}")
  set_source_files_properties(osmesa_backend.cpp PROPERTIES COMPILE_DEFINITIONS
    "WMSIM_OSMESA_SONAME=\"${osmesa_soname}\";WMSIM_OSMESA_LIBRARY=\"${OSMESA_LIBRARY}\"")
  # GL headers are seen by osmesa_backend.cpp only; the include path is private.
  target_include_directories(wmsim_render PRIVATE ${OSMESA_INCLUDE_DIR})
  set_source_files_properties(render_run.cpp PROPERTIES COMPILE_DEFINITIONS "WMSIM_WITH_OSMESA=1")
else()
  set_source_files_properties(render_run.cpp PROPERTIES COMPILE_DEFINITIONS "WMSIM_WITH_OSMESA=0")
endif()
# The video's colour conversion vectorizes at -O3 (integer arithmetic: the bytes do not change).
set_source_files_properties(yuv.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>")
