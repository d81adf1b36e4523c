# policies: the plug-in SDK (sdk/), the DRQN (drqn/), and the built-in policies, one folder each, with
# the planners' shared machinery (burn evaluation, the final-Pc risk, the planning schedule) here.
add_subdirectory(sdk)
add_subdirectory(drqn)

# The built-in policies and the process-wide registry that holds them (cambench/policies/builtins.h);
# their internals' headers (burn_evaluator.h, final_pc_risk.h) are for this build's benchmarks and
# tests, not installed.
add_library(cambench_policies
  builtins.cpp
  burn_evaluator.cpp
  final_pc_risk.cpp
  planning.cpp
  blind/blind.cpp
  cem/cem_planner.cpp
  nlopt/nlopt_planner.cpp
  noop/noop.cpp
  operational/operational.cpp
  random/random_policy.cpp
  threshold/threshold.cpp
)
add_library(cambench::policies ALIAS cambench_policies)
target_include_directories(cambench_policies
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cambench_policies PUBLIC cambench_sdk PRIVATE cambench_drqn NLopt::nlopt_cxx)
set_target_properties(cambench_policies PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The example plug-in, built here for the conformance test (and out of tree by a test of the
# installed SDK).
add_subdirectory(examples/radial_kick)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_policies_test
    SOURCES burn_evaluator_test.cpp conformance_test.cpp controls_test.cpp final_pc_risk_test.cpp
            planning_test.cpp
    LIBS cambench_policies cambench_drqn cambench_scenarios cambench_core_testing)
  # The built-ins' own tests also check their private pieces (the planners' loop).
  target_include_directories(cambench_policies_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(cambench_policies_test PRIVATE
    CAMBENCH_EXAMPLE_PLUGIN="$<TARGET_FILE:radial_kick>")
  add_dependencies(cambench_policies_test radial_kick)

  add_test(NAME plugin_out_of_tree
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/radial_kick/out_of_tree_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(plugin_out_of_tree PROPERTIES TIMEOUT 600)
endif()
