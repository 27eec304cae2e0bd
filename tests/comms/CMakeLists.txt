wmsim_test(comms_shifted_gamma_test shifted_gamma_test.cpp LIBS wmsim_comms)
wmsim_test(comms_link_chain_test link_chain_test.cpp LIBS wmsim_comms)
wmsim_test(comms_network_test network_test.cpp LIBS wmsim_comms)
wmsim_test(comms_delivery_queue_test delivery_queue_test.cpp LIBS wmsim_comms)
wmsim_test(comms_trace_test trace_test.cpp LIBS wmsim_comms)
wmsim_test(comms_network_fit_test network_fit_test.cpp LIBS wmsim_comms)
# network.model ns3: only where ns-3 was found (the build without it says what is missing).
if(WMSIM_NS3)
  wmsim_test(comms_ns3_network_test ns3_network_test.cpp LIBS wmsim_comms)
  # The module's loading, with modules of another interface version and of other sources to refuse.
  add_library(comms_ns3_stale_module MODULE ns3_stale_module.cpp)
  target_include_directories(comms_ns3_stale_module PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(comms_ns3_stale_module PRIVATE STALE_VERSION=1)
  add_library(comms_ns3_other_sources_module MODULE ns3_stale_module.cpp)
  target_include_directories(comms_ns3_other_sources_module PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(comms_ns3_other_sources_module PRIVATE STALE_VERSION=0)
  wmsim_test(comms_ns3_module_test ns3_module_test.cpp LIBS wmsim_comms)
  add_dependencies(comms_ns3_module_test comms_ns3_stale_module comms_ns3_other_sources_module)
  target_compile_definitions(comms_ns3_module_test PRIVATE NS3_MODULE="$<TARGET_FILE:wmsim_ns3>"
    STALE_MODULE="$<TARGET_FILE:comms_ns3_stale_module>"
    OTHER_SOURCES_MODULE="$<TARGET_FILE:comms_ns3_other_sources_module>")
endif()
