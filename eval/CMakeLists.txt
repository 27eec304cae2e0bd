add_library(wmsim_eval metrics.cpp statistics.cpp samples.cpp sketch.cpp consistency.cpp evaluator.cpp sweep.cpp plot.cpp report.cpp robustness.cpp gospa.cpp provenance.cpp)
# wmsim_estimators: the Hungarian solver behind GOSPA and OSPA (estimators/assignment.hpp).
target_link_libraries(wmsim_eval PUBLIC wmsim_core PRIVATE wmsim_estimators Boost::headers yaml-cpp)
