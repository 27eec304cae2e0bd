add_library(wmsim_eval metrics.cpp statistics.cpp samples.cpp sketch.cpp consistency.cpp evaluator.cpp sweep.cpp plot.cpp report.cpp robustness.cpp)
target_link_libraries(wmsim_eval PUBLIC wmsim_core PRIVATE Boost::headers yaml-cpp)
