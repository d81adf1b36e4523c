cambench_add_core_library(astro
  SOURCES build_info.cpp constants.cpp force_model.cpp frames.cpp kepler.cpp propagator.cpp screening.cpp
          sgp4.cpp short_vector_kernels.cpp time.cpp tle.cpp two_body_motion.cpp
  PUBLIC cambench_base
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint SUNDIALS::sunnonlinsolnewton
          SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_astro_test
    SOURCES closest_approach_test.cpp force_model_test.cpp frames_test.cpp kepler_test.cpp propagator_test.cpp
            screening_test.cpp sgp4_test.cpp short_vector_kernels_test.cpp time_test.cpp tle_test.cpp
    LIBS cambench_astro cambench_core_testing SUNDIALS::cvode SUNDIALS::nvecserial)
  # The room's own tests also check its private pieces (the short-vector kernels).
  target_include_directories(cambench_astro_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
