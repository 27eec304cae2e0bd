# A finished run read back for replay: the run folder's files as tables (recording.hpp) and what
# each robot's inbox held at a time (inbox.hpp), for the renderer and the MCAP export alike.
add_library(wmsim_replay recording.cpp inbox.cpp palette.cpp)
target_link_libraries(wmsim_replay PUBLIC wmsim_model)
