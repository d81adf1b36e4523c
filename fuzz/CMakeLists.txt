# libFuzzer harnesses (docs/fuzzing.md), built by the `fuzz` preset with clang; scripts/fuzz.sh runs
# each on its seeds for a bounded time. Every library they reach is compiled with
# -fsanitize=fuzzer-no-link (the top-level CMakeLists), the harnesses link libFuzzer's main.
set(CAMBENCH_FUZZ_TARGETS cdm bank_line space_navigator spec drqn_model q_values tle)
foreach(target IN LISTS CAMBENCH_FUZZ_TARGETS)
  add_executable(cambench_fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(cambench_fuzz_${target} PRIVATE cambench_scenarios cambench_policies cambench_drqn)
  target_link_options(cambench_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  list(APPEND _cambench_fuzz_executables cambench_fuzz_${target})
endforeach()
add_executable(cambench_fuzz_seeds make_seeds.cpp)
target_link_libraries(cambench_fuzz_seeds PRIVATE cambench_scenarios cambench_policies cambench_drqn)
add_custom_target(cambench_fuzzers DEPENDS ${_cambench_fuzz_executables} cambench_fuzz_seeds)
