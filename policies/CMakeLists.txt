add_library(cambench_policies
  builtin.cpp
  burn_evaluator.cpp
  planning.cpp
  registry.cpp
  cem/cem_planner.cpp
  nlopt/nlopt_planner.cpp
  noop/noop.cpp
  threshold/threshold.cpp
)
add_library(cambench::policies ALIAS cambench_policies)
target_include_directories(cambench_policies
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cambench_policies PUBLIC cambench_core cambench_scenarios PRIVATE NLopt::nlopt_cxx)
set_target_properties(cambench_policies PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_policies_test
    SOURCES registry_test.cpp
    LIBS cambench_policies)
endif()
