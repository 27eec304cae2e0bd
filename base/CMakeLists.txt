# Utilities that know nothing of robots: time, geometry, RNG streams, CSV, files and locks,
# processes, a team of threads, reflection of parameter structs, assertions, errors, the
# assignment solver.
add_library(wmsim_base assert.cpp rng.cpp reflect.cpp csv.cpp files.cpp process.cpp assignment.cpp
  thread_team.cpp)
target_link_libraries(wmsim_base PUBLIC wmsim_options Threads::Threads)
