# The domain's plain data: scenario and estimator parameters, messages, the variants, the run
# folder's layout.
add_library(wmsim_model variants.cpp)
target_link_libraries(wmsim_model PUBLIC wmsim_base)
