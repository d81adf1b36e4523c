# The paper's DRQN, whole: the LSTM Q-network with its own backpropagation, the TD loss, episodic
# replay, the policy, its trainer and its model files.
add_library(cambench_drqn
  drqn_model_file.cpp
  drqn_options.cpp
  drqn_policy.cpp
  drqn_trainer.cpp
  episode_replay.cpp
  inputs.cpp
  lstm_q_network.cpp
  td_learning.cpp
)
add_library(cambench::drqn ALIAS cambench_drqn)
target_include_directories(cambench_drqn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cambench_drqn PUBLIC cambench_sdk PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(cambench_drqn PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_drqn_test
    SOURCES lstm_q_network_test.cpp memory_task_test.cpp model_file_test.cpp training_options_test.cpp
    LIBS cambench_drqn cambench_policies cambench_scenarios cambench_core_testing)
  # The DRQN's own tests also check its private pieces (the inputs).
  target_include_directories(cambench_drqn_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

  # The network against PyTorch (python3-torch; skips without it): Q-values through `cambench
  # q-values`, one learning step's gradients through this helper.
  add_executable(cambench_drqn_torch_check torch_check_main.cpp)
  target_link_libraries(cambench_drqn_torch_check PRIVATE cambench_drqn nlohmann_json::nlohmann_json)
  add_test(NAME drqn_torch_cross_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/torch_cross_check.py
                   $<TARGET_FILE:cambench> $<TARGET_FILE:cambench_drqn_torch_check>)
  set_tests_properties(drqn_torch_cross_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
