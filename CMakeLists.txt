cmake_minimum_required(VERSION 3.25)
project(cambench VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Benchmark harness for spacecraft collision-avoidance-maneuver policies")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# ISO mode: GNU mode would let GCC contract a*b+c into FMA, changing results between machines.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAMBENCH_NATIVE "Optimise for the building machine (-march=native)" ON)
set(CAMBENCH_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(CAMBENCH_BUILD_TESTS "Build the test suite" ON)
option(CAMBENCH_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(CAMBENCH_BUILD_PYTHON "Build the Python module (python/) when pybind11 and Python's headers are found" ON)
option(CAMBENCH_FUZZ "Build the libFuzzer harnesses (fuzz/; clang only, the fuzz preset)" OFF)
option(CAMBENCH_WITH_MPI "Spread `cambench run` over the processes of mpirun when Open MPI is found (docs/cluster.md)" ON)

add_compile_options(-Wall -Wextra -ffp-contract=off)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _cambench_build_type)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_cambench_build_type}} -Wall -Wextra -ffp-contract=off"
       CAMBENCH_FLAGS)
if(CAMBENCH_NATIVE)
  add_compile_options(-march=native)
  string(APPEND CAMBENCH_FLAGS " -march=native")
endif()
if(CAMBENCH_SANITIZE)
  add_compile_options(-fsanitize=${CAMBENCH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${CAMBENCH_SANITIZE})
  string(APPEND CAMBENCH_FLAGS " -fsanitize=${CAMBENCH_SANITIZE}")
endif()

if(CAMBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CAMBENCH_FUZZ needs clang (libFuzzer); use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# 6 (Debian bookworm) or 7 (core/astro/sundials_compat.h): no version in the call, since 6.4's config refuses
# version ranges.
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial sunnonlinsolfixedpoint sunnonlinsolnewton
             sunlinsoldense sunmatrixdense)
if(SUNDIALS_VERSION VERSION_LESS 6 OR NOT SUNDIALS_VERSION VERSION_LESS 8)
  message(FATAL_ERROR "cambench: SUNDIALS 6 or 7 is needed, found ${SUNDIALS_VERSION}")
endif()
# Debian installs two NLopt configs; the C one lacks some algorithms (design §3): prefer the C++ one,
# under the multiarch folder of this machine (x86_64-linux-gnu, aarch64-linux-gnu, ...). Elsewhere
# find_package searches as usual (or give -DNLopt_DIR=...).
if(NOT NLopt_DIR AND CMAKE_LIBRARY_ARCHITECTURE
   AND EXISTS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx/NLoptConfig.cmake")
  set(NLopt_DIR "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx" CACHE PATH "NLopt's C++ CMake config")
endif()
find_package(NLopt REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Optional: without it (or with CAMBENCH_WITH_MPI=OFF) the build is the same, one process.
if(CAMBENCH_WITH_MPI)
  # MPI's C interface from C++ (the project enables no C compiler); not the deprecated C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX QUIET)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "cambench: built without MPI (install libopenmpi-dev and openmpi-bin for mpirun)")
  endif()
endif()

# The Python module (python/, docs/python.md): built when pybind11 (pybind11-dev) and Python's headers
# (python3-dev) are found.
if(CAMBENCH_BUILD_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND AND Python3_Development.Module_FOUND)
    # The importable package: build/<preset>/python/cambench.
    set(CAMBENCH_PYTHON_PATH "${CMAKE_BINARY_DIR}/python")
    # Where `cmake --install` puts it, relative to the prefix: the interpreter's own site folder under
    # the prefix when it has one (Debian's /usr/local/lib/python3.X/dist-packages, a venv's
    # site-packages), else lib/python3.X/site-packages (then on PYTHONPATH).
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c
              "import os, site, sys; p = os.path.realpath(sys.argv[1]); c = [os.path.relpath(d, p) for d in sys.path + site.getsitepackages() if os.path.basename(d) in ('site-packages', 'dist-packages') and os.path.realpath(d).startswith(p + os.sep)]; print(c[0] if c else '')"
              ${CMAKE_INSTALL_PREFIX}
      OUTPUT_VARIABLE _cambench_site OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT _cambench_site)
      set(_cambench_site "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
    endif()
    set(CAMBENCH_PYTHON_INSTALL_DIR "${_cambench_site}" CACHE STRING
        "Where cmake --install puts the Python package, relative to the install prefix")
  else()
    message(STATUS "cambench: the Python module is not built (install pybind11-dev and python3-dev)")
  endif()
endif()

if(CAMBENCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CAMBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# The published files the tests and examples read (CDMs, Space Navigator scenarios; data/README.md).
set(CAMBENCH_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "The folder of the test data (data/)")

# cambench_add_test(NAME SOURCES... LIBS...): one GoogleTest binary, each suite a ctest entry.
function(cambench_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CAMBENCH_DATA_DIR="${CAMBENCH_DATA_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
endfunction()

include(GNUInstallDirs)
add_subdirectory(core)
add_subdirectory(scenarios)
add_subdirectory(policies)
add_subdirectory(bench)
if(CAMBENCH_PYTHON_PATH)
  add_subdirectory(python)
endif()
if(CAMBENCH_FUZZ)
  add_subdirectory(fuzz)
endif()

# The installed package. The component `sdk` is what a plug-in author needs: find_package(cambench)
# gives cambench::sdk (policies, registry, plug-in entry, episode, conformance) on cambench::core
# (base, astro, conjunction, env) and cambench::scenarios, static libraries, position-independent,
# with their headers. The component `cli` is the `cambench` binary, `python` the Python package
# (python/CMakeLists.txt). The built-in policies, the DRQN,
# the runner and the command line's libraries are not installed: a plug-in does not build on them.
include(CMakePackageConfigHelpers)
install(TARGETS cambench_base cambench_astro cambench_conjunction cambench_env cambench_core cambench_scenarios
                cambench_sdk
        EXPORT cambenchTargets COMPONENT sdk
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY core/base/include/ core/astro/include/ core/conjunction/include/ core/env/include/
                  scenarios/include/ policies/sdk/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sdk)
install(TARGETS cambench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
install(EXPORT cambenchTargets NAMESPACE cambench:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cambench
        COMPONENT sdk)
configure_package_config_file(cmake/cambenchConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cambenchConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cambench)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cambenchConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cambenchConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cambenchConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cambench COMPONENT sdk)
