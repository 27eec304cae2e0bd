add_library(wmsim_comms shifted_gamma.cpp link_chain.cpp network.cpp trace.cpp network_fit.cpp ns3_network.cpp)
target_link_libraries(wmsim_comms PUBLIC wmsim_model PRIVATE Boost::headers)
# network.model ns3: ns-3's side is C++17 (ns-3 3.37's headers do not compile as C++20), behind
# the plain interface of ns3_backend.hpp, and a shared module of its own, the only object that
# links ns-3: comms/ns3_module.cpp loads it when the first Ns3Network is made, so no other process
# maps ns-3. It is looked for beside the program (or the Python module) in an installed tree, then
# where this build makes it.
if(WMSIM_NS3)
  add_library(wmsim_ns3 MODULE ns3_backend.cpp)
  # The module's sources, hashed on both sides of the table (ns3_backend.hpp's Api::sources); a
  # change to either file configures again, so the hash follows them.
  file(SHA256 ${CMAKE_CURRENT_SOURCE_DIR}/ns3_backend.hpp _ns3_hpp)
  file(SHA256 ${CMAKE_CURRENT_SOURCE_DIR}/ns3_backend.cpp _ns3_cpp)
  string(SHA256 _ns3_sources "${_ns3_hpp} ${_ns3_cpp}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ns3_backend.hpp ns3_backend.cpp)
  target_compile_definitions(wmsim_ns3 PRIVATE WMSIM_NS3_SOURCES="${_ns3_sources}")
  set_target_properties(wmsim_ns3 PROPERTIES CXX_STANDARD 17)
  target_include_directories(wmsim_ns3 PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(wmsim_ns3 PRIVATE ns3::libwifi ns3::libinternet ns3::libmobility ns3::libpropagation
    ns3::libnetwork ns3::libcore)
  target_link_options(wmsim_ns3 PRIVATE -Wl,--no-undefined)
  # Every program and module that links the comms code is built with the module beside it.
  add_dependencies(wmsim_comms wmsim_ns3)
  include(GNUInstallDirs)
  target_sources(wmsim_comms PRIVATE ns3_module.cpp)
  target_link_libraries(wmsim_comms PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(wmsim_comms PRIVATE WMSIM_WITH_NS3=1 WMSIM_NS3_MODULE="$<TARGET_FILE:wmsim_ns3>"
    WMSIM_NS3_SOURCES="${_ns3_sources}"
    WMSIM_LIBDIR="${CMAKE_INSTALL_LIBDIR}" WMSIM_PYTHON_DIR="${WMSIM_PYTHON_DIR}")
else()
  target_compile_definitions(wmsim_comms PRIVATE WMSIM_WITH_NS3=0)
endif()
