add_library(cambench_core
  build_info.cpp
  collision_probability.cpp
  conjunction_prediction.cpp
  constants.cpp
  covariance.cpp
  environment.cpp
  environment_features.cpp
  environment_options.cpp
  environment_scoring.cpp
  observation_model.cpp
  files.cpp
  force_model.cpp
  format.cpp
  frames.cpp
  kepler.cpp
  parallel.cpp
  propagator.cpp
  two_body_motion.cpp
  random.cpp
  reward.cpp
  scenario.cpp
  screening.cpp
  sgp4.cpp
  short_vector_kernels.cpp
  spec_string.cpp
  time.cpp
  tle.cpp
)
add_library(cambench::core ALIAS cambench_core)
target_include_directories(cambench_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(cambench_core
  PUBLIC Eigen3::Eigen
  PRIVATE Threads::Threads SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint SUNDIALS::sunnonlinsolnewton
          SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense)
set_target_properties(cambench_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
target_compile_features(cambench_core PUBLIC cxx_std_20)
# Code built against these headers (plug-ins) must see Eigen's types with the same alignment.
if(CAMBENCH_NATIVE)
  target_compile_options(cambench_core INTERFACE -march=native)
endif()

# Test and benchmark helpers (random orbits, independent reference solutions, planted conjunctions),
# with headers of their own.
if(CAMBENCH_BUILD_TESTS OR CAMBENCH_BUILD_BENCHMARKS)
  add_library(cambench_core_testing STATIC testing/test_support.cpp)
  target_link_libraries(cambench_core_testing PUBLIC cambench_core)
  target_include_directories(cambench_core_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
endif()

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_core_test
    SOURCES
      kepler_test.cpp
      frames_test.cpp
      force_model_test.cpp
      format_test.cpp
      propagator_test.cpp
      short_vector_kernels_test.cpp
      closest_approach_test.cpp
      collision_probability_test.cpp
      covariance_test.cpp
      quadrature_test.cpp
      parallel_test.cpp
      random_test.cpp
      reward_test.cpp
      scenario_test.cpp
      environment_test.cpp
      files_test.cpp
      spec_string_test.cpp
      time_test.cpp
      sgp4_test.cpp
      screening_test.cpp
      tle_test.cpp
    LIBS cambench_core_testing SUNDIALS::cvode SUNDIALS::nvecserial)
  # core's own tests also check its private pieces (kernels, quadrature).
  target_include_directories(cambench_core_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
