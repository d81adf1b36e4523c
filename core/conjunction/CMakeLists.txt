cambench_add_core_library(conjunction
  SOURCES collision_probability.cpp conjunction_prediction.cpp covariance.cpp linearized_prediction.cpp
  PUBLIC cambench_astro)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_conjunction_test
    SOURCES collision_probability_test.cpp conjunction_prediction_test.cpp covariance_test.cpp linearized_prediction_test.cpp quadrature_test.cpp
    LIBS cambench_conjunction cambench_core_testing)
  # The room's own tests also check its private pieces (the quadrature).
  target_include_directories(cambench_conjunction_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
