# libFuzzer harnesses; configure with clang and -DWMSIM_FUZZ=ON (scripts/fuzz.sh does it).
foreach(h scenario csv sketch)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_compile_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scenario PRIVATE wmsim_scenarios)
target_link_libraries(fuzz_csv PRIVATE wmsim_base)
target_link_libraries(fuzz_sketch PRIVATE wmsim_eval)
