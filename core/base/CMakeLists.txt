cambench_add_core_library(base
  SOURCES files.cpp format.cpp parallel.cpp random.cpp spec_string.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE Threads::Threads)
# Code built against these headers (plug-ins) must see Eigen's types with the same alignment.
if(CAMBENCH_NATIVE)
  target_compile_options(cambench_base INTERFACE -march=native)
endif()

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_base_test
    SOURCES files_test.cpp format_test.cpp parallel_test.cpp random_test.cpp spec_string_test.cpp
    LIBS cambench_base cambench_core_testing)
endif()
