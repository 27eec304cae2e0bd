add_library(wmsim_comms shifted_gamma.cpp link_chain.cpp network.cpp)
target_link_libraries(wmsim_comms PUBLIC wmsim_model PRIVATE Boost::headers)
