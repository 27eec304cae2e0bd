# Scoring one run: the metrics, GOSPA, consistency, the evaluator and the run files it writes
# (errors.bin, errors.sketch, summary.csv), provenance records, and the statistics they share
# with the studies.
add_library(wmsim_eval metrics.cpp statistics.cpp samples.cpp sketch.cpp consistency.cpp evaluator.cpp gospa.cpp provenance.cpp)
target_link_libraries(wmsim_eval PUBLIC wmsim_model PRIVATE Boost::headers yaml-cpp)
