# Studies over folders of finished runs: the sweep grid and sweep.yaml, pooling, slices, the
# verdicts and the report, the robustness of verdicts, and the figures (gnuplot).
add_library(wmsim_study sweep.cpp benchmark.cpp network_fit.cpp consistency_over_runs.cpp design.cpp inference.cpp plot.cpp report.cpp robustness.cpp text.cpp worlds.cpp)
target_link_libraries(wmsim_study PUBLIC wmsim_eval wmsim_comms PRIVATE wmsim_scenarios Boost::headers yaml-cpp)
