add_library(wmsim_comms shifted_gamma.cpp link_chain.cpp network.cpp trace.cpp network_fit.cpp ns3_network.cpp)
target_link_libraries(wmsim_comms PUBLIC wmsim_model PRIVATE Boost::headers)
# network.model ns3: ns-3's side is C++17 (ns-3 3.37's headers do not compile as C++20), behind
# the plain interface of ns3_backend.hpp.
if(WMSIM_NS3)
  add_library(wmsim_ns3 STATIC ns3_backend.cpp)
  set_target_properties(wmsim_ns3 PROPERTIES CXX_STANDARD 17)
  target_include_directories(wmsim_ns3 PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(wmsim_ns3 PRIVATE ns3::libwifi ns3::libinternet ns3::libmobility ns3::libpropagation
    ns3::libnetwork ns3::libcore)
  target_link_libraries(wmsim_comms PRIVATE wmsim_ns3)
  target_compile_definitions(wmsim_comms PRIVATE WMSIM_WITH_NS3=1)
else()
  target_compile_definitions(wmsim_comms PRIVATE WMSIM_WITH_NS3=0)
endif()
