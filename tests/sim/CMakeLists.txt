wmsim_test(sim_cli_test cli_test.cpp LIBS wmsim_model)
add_dependencies(sim_cli_test wmsim)
target_compile_definitions(sim_cli_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>")
wmsim_test(sim_faults_test faults_test.cpp LIBS wmsim_sim)
wmsim_test(sim_reliability_test reliability_test.cpp LIBS wmsim_model)
add_dependencies(sim_reliability_test wmsim)
target_compile_definitions(sim_reliability_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>")
wmsim_test(sim_pinned_test pinned_test.cpp LIBS wmsim_sim)
wmsim_test(sim_opponents_test opponents_test.cpp LIBS wmsim_sim)
wmsim_test(sim_sweep_runner_test sweep_runner_test.cpp LIBS wmsim_sim)
wmsim_test(sim_slurm_scripts_test slurm_scripts_test.cpp LIBS wmsim_sim)

# Plugins built for the tests: one with well- and ill-behaved world models, one for another
# interface version, one that is no plugin at all. Only the public header: no wmsim library.
foreach(p test_plugins wrong_version no_entry bad_name)
  add_library(wmsim_${p} MODULE plugins/${p}.cpp)
  target_link_libraries(wmsim_${p} PRIVATE wmsim_options)
endforeach()
wmsim_test(sim_plugin_test plugin_test.cpp LIBS wmsim_model)
add_dependencies(sim_plugin_test wmsim wmsim_test_plugins wmsim_wrong_version wmsim_no_entry wmsim_bad_name)
target_compile_definitions(sim_plugin_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>"
  TEST_PLUGIN="$<TARGET_FILE:wmsim_test_plugins>" WRONG_VERSION_PLUGIN="$<TARGET_FILE:wmsim_wrong_version>"
  NO_ENTRY_PLUGIN="$<TARGET_FILE:wmsim_no_entry>" BAD_NAME_PLUGIN="$<TARGET_FILE:wmsim_bad_name>")

# The example plugin, built against the installed package as a user would build it.
add_test(NAME sim/ExamplePlugin.BuildsAgainstTheInstalledPackageAndIsScoredBesideT
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_plugin_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/example_plugin_work)
set_tests_properties(sim/ExamplePlugin.BuildsAgainstTheInstalledPackageAndIsScoredBesideT PROPERTIES TIMEOUT 600)

# Studies of any shape through the program: grids, worlds, slices, shards, collect, status, plot.
wmsim_test(sim_study_test study_test.cpp LIBS wmsim_model)
add_dependencies(sim_study_test wmsim)
target_compile_definitions(sim_study_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>")

# A sharded sweep through a real single-node Slurm (scripts/slurm-local.sh; needs root).
add_test(NAME sim/Slurm.AShardedSweepCompletesAndResumesAfterAScancel
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/slurm_work)
set_tests_properties(sim/Slurm.AShardedSweepCompletesAndResumesAfterAScancel PROPERTIES TIMEOUT 900 LABELS slurm
  RUN_SERIAL TRUE)
wmsim_test(sim_beyond_test beyond_test.cpp LIBS wmsim_model)
add_dependencies(sim_beyond_test wmsim)
target_compile_definitions(sim_beyond_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>")

# Provenance: what a run records of the code that made it, and what sweeps and pooling do with it.
wmsim_test(sim_provenance_test provenance_test.cpp LIBS wmsim_model)
add_dependencies(sim_provenance_test wmsim wmsim_test_plugins)
target_compile_definitions(sim_provenance_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>"
  TEST_PLUGIN="$<TARGET_FILE:wmsim_test_plugins>" WMSIM_VERSION="${PROJECT_VERSION}")
wmsim_test(sim_benchmark_test benchmark_test.cpp LIBS wmsim_model)
add_dependencies(sim_benchmark_test wmsim wmsim_test_plugins)
target_compile_definitions(sim_benchmark_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>"
  TEST_PLUGIN="$<TARGET_FILE:wmsim_test_plugins>")
# network.model trace end to end: every variant under a trace, refusals, provenance of the trace.
wmsim_test(sim_network_trace_test network_trace_test.cpp LIBS wmsim_model)
add_dependencies(sim_network_trace_test wmsim)
target_compile_definitions(sim_network_trace_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>")
# network.model ns3 end to end: only where ns-3 was found (scripts/build-minimal.sh checks the
# build without it says what is missing).
if(WMSIM_NS3)
  wmsim_test(sim_network_ns3_test network_ns3_test.cpp LIBS wmsim_model)
  add_dependencies(sim_network_ns3_test wmsim)
  target_compile_definitions(sim_network_ns3_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>")
endif()
