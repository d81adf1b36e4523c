# The DRQN's network and learning machinery (LSTM Q-network with its own backpropagation, TD loss,
# episodic replay): a library of its own, used by the drqn policy and trainer, their tests and the
# micro-benchmarks.
add_library(cambench_drqn
  drqn/episode_replay.cpp
  drqn/lstm_q_network.cpp
  drqn/td_learning.cpp
)
add_library(cambench::drqn ALIAS cambench_drqn)
target_include_directories(cambench_drqn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/drqn/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(cambench_drqn PUBLIC cambench_core)
set_target_properties(cambench_drqn PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME drqn)

add_library(cambench_policies
  builtin.cpp
  burn_evaluator.cpp
  conformance.cpp
  final_pc_risk.cpp
  discrete_actions.cpp
  episode.cpp
  planning.cpp
  plugin.cpp
  registry.cpp
  cem/cem_planner.cpp
  drqn/drqn_options.cpp
  drqn/drqn_policy.cpp
  drqn/drqn_model_file.cpp
  drqn/drqn_trainer.cpp
  drqn/inputs.cpp
  nlopt/nlopt_planner.cpp
  noop/noop.cpp
  threshold/threshold.cpp
  operational/operational.cpp
  random/random_policy.cpp
  blind/blind.cpp
)
add_library(cambench::policies ALIAS cambench_policies)
target_include_directories(cambench_policies
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cambench_policies PUBLIC cambench_core cambench_drqn ${CMAKE_DL_LIBS}
                      PRIVATE cambench_scenarios NLopt::nlopt_cxx nlohmann_json::nlohmann_json)
set_target_properties(cambench_policies PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME policies)

# The example plug-in, built here for the conformance test (and out of tree by a test of the
# installed package).
add_subdirectory(examples/radial_kick)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_policies_test
    SOURCES registry_test.cpp conformance_test.cpp burn_evaluator_test.cpp episode_test.cpp controls_test.cpp
            final_pc_risk_test.cpp
    LIBS cambench_policies cambench_scenarios cambench_core_testing)
  target_compile_definitions(cambench_policies_test PRIVATE
    CAMBENCH_EXAMPLE_PLUGIN="$<TARGET_FILE:radial_kick>")
  add_dependencies(cambench_policies_test radial_kick)
  cambench_add_test(cambench_drqn_test
    SOURCES drqn/lstm_q_network_test.cpp drqn/memory_task_test.cpp drqn/model_file_test.cpp
            drqn/training_options_test.cpp
    LIBS cambench_policies cambench_scenarios cambench_core_testing)
  # The policies library's own tests also check its private pieces (the action choice, the inputs).
  target_include_directories(cambench_drqn_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

  # The network against PyTorch (python3-torch; skips without it): Q-values through `cambench
  # q-values`, one learning step's gradients through this helper.
  add_executable(cambench_drqn_torch_check drqn/torch_check_main.cpp)
  target_link_libraries(cambench_drqn_torch_check PRIVATE cambench_policies nlohmann_json::nlohmann_json)
  add_test(NAME drqn_torch_cross_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/drqn/torch_cross_check.py
                   $<TARGET_FILE:cambench> $<TARGET_FILE:cambench_drqn_torch_check>)
  set_tests_properties(drqn_torch_cross_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

if(CAMBENCH_BUILD_TESTS)
  add_test(NAME plugin_out_of_tree
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/radial_kick/out_of_tree_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(plugin_out_of_tree PROPERTIES TIMEOUT 600)
endif()
