# Benchmarks print figures; they are not tests. Run them from build/bench/.
find_package(benchmark REQUIRED)

add_executable(physics_bench physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE wmsim_physics)

add_executable(comms_bench comms_bench.cpp)
target_link_libraries(comms_bench PRIVATE wmsim_comms benchmark::benchmark benchmark::benchmark_main)

if(WMSIM_RENDER)  # the OSMesa backend's figures
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE wmsim_render)
  add_executable(frame_bench frame_bench.cpp)
  target_link_libraries(frame_bench PRIVATE wmsim_render benchmark::benchmark benchmark::benchmark_main)
endif()

add_executable(run_bench run_bench.cpp)
target_link_libraries(run_bench PRIVATE wmsim_cli)

add_executable(estimators_bench estimators_bench.cpp)
target_link_libraries(estimators_bench PRIVATE wmsim_estimators benchmark::benchmark benchmark::benchmark_main)

add_executable(soak_bench soak_bench.cpp)
target_link_libraries(soak_bench PRIVATE wmsim_sim)

add_executable(world_bench world_bench.cpp)
target_link_libraries(world_bench PRIVATE wmsim_scenarios wmsim_physics wmsim_sensors benchmark::benchmark benchmark::benchmark_main)

add_executable(pool_bench pool_bench.cpp)
target_link_libraries(pool_bench PRIVATE wmsim_sim)

add_executable(team_bench team_bench.cpp)
target_link_libraries(team_bench PRIVATE wmsim_sim)
