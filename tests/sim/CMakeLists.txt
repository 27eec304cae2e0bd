wmsim_test(sim_cli_test cli_test.cpp LIBS wmsim_core)
add_dependencies(sim_cli_test wmsim)
target_compile_definitions(sim_cli_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>")
wmsim_test(sim_faults_test faults_test.cpp LIBS wmsim_sim)
