# core: four libraries, each a folder with its public headers under include/cambench/<room>/, each
# depending only on those before it:
#   base         formatting, files, random numbers, worker threads, spec strings, vector types
#   astro        time, frames, Keplerian elements, force models, CVODE propagation, SGP4, TLEs, screening
#   conjunction  covariances, collision probability, the prediction of encounters from reported states
#   env          the POMDP: scenarios, the environment, its observation model, reward and scoring
# cambench::core is all four, for code that wants the whole of it.

# cambench_add_core_library(NAME SOURCES... PUBLIC deps... PRIVATE deps...): one room of core.
function(cambench_add_core_library room)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target cambench_${room})
  add_library(${target} ${ARG_SOURCES})
  add_library(cambench::${room} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${room})
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

add_subdirectory(base)
add_subdirectory(astro)
add_subdirectory(conjunction)
add_subdirectory(env)

add_library(cambench_core INTERFACE)
add_library(cambench::core ALIAS cambench_core)
target_link_libraries(cambench_core INTERFACE cambench_base cambench_astro cambench_conjunction cambench_env)
set_target_properties(cambench_core PROPERTIES EXPORT_NAME core)

# Test and benchmark helpers (random orbits, independent reference solutions, planted conjunctions),
# with headers of their own.
if(CAMBENCH_BUILD_TESTS OR CAMBENCH_BUILD_BENCHMARKS)
  add_library(cambench_core_testing STATIC testing/test_support.cpp)
  target_link_libraries(cambench_core_testing PUBLIC cambench_astro)
  target_include_directories(cambench_core_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
endif()
