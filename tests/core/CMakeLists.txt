wmsim_test(core_geometry_test geometry_test.cpp LIBS wmsim_core)
wmsim_test(core_rng_test rng_test.cpp LIBS wmsim_core)
wmsim_test(core_csv_test csv_test.cpp LIBS wmsim_core)
wmsim_test(core_files_test files_test.cpp LIBS wmsim_core)
