cambench_add_core_library(env
  SOURCES discrete_actions.cpp environment.cpp environment_features.cpp environment_options.cpp environment_scoring.cpp
          observation_model.cpp reward.cpp scenario.cpp
  PUBLIC cambench_conjunction)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_env_test
    SOURCES environment_test.cpp reward_test.cpp scenario_test.cpp
    LIBS cambench_env cambench_core_testing)
  # The fast features are measured on a generated bank: the generator is a room above, for this test only.
  cambench_add_test(cambench_fast_features_test
    SOURCES fast_features_test.cpp
    LIBS cambench_env cambench_scenarios)
endif()
