find_package(CLI11 REQUIRED CONFIG)

# Version and build provenance, fixed at configure time.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE CAMBENCH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CAMBENCH_GIT_COMMIT)
  set(CAMBENCH_GIT_COMMIT "unknown")
endif()
configure_file(cli/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cambench_version.h @ONLY)

# The runner and reporter: episodes, statistics, CSV tables, provenance.
add_library(cambench_runner STATIC
  runner/cluster.cpp
  runner/episode_table.cpp
  runner/merge.cpp
  runner/progress.cpp
  runner/provenance.cpp
  runner/reports.cpp
  runner/reproduce.cpp
  runner/resumable_table.cpp
  runner/runner.cpp
  runner/statistics.cpp
  runner/training.cpp)
target_include_directories(cambench_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/runner/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/runner)
target_link_libraries(cambench_runner PUBLIC cambench_policies cambench_drqn cambench_scenarios
                      PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(cambench_runner PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(MPI_CXX_FOUND)
  target_link_libraries(cambench_runner PRIVATE MPI::MPI_CXX)
  target_compile_definitions(cambench_runner PRIVATE CAMBENCH_HAVE_MPI)
endif()

# The command line: one subcommand a file (cli/), each built on the libraries' public headers; a
# library, so that the Python module runs the same commands (python/).
add_library(cambench_cli STATIC
  cli/cli_main.cpp
  cli/cli_common.cpp
  cli/generate_command.cpp
  cli/import_command.cpp
  cli/pc_command.cpp
  cli/propagate_command.cpp
  cli/screen_command.cpp
  cli/run_command.cpp
  cli/reproduce_command.cpp
  cli/train_command.cpp)
set_target_properties(cambench_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(cambench_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cambench_cli PUBLIC cambench_core cambench_scenarios cambench_runner CLI11::CLI11)
# reproduce runs the analysis scripts of this source tree unless told another folder.
target_compile_definitions(cambench_cli PRIVATE CAMBENCH_ANALYSIS_DIR="${PROJECT_SOURCE_DIR}/analysis")
if(CAMBENCH_PYTHON_PATH)
  # run --python-policy hands the run to `python3 -m cambench` with the package installed beside the
  # binary (<bindir>/../CAMBENCH_PYTHON_INSTALL_DIR) or else this build's.
  file(RELATIVE_PATH _cambench_bin_to_prefix ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX})
  target_compile_definitions(cambench_cli PRIVATE CAMBENCH_PYTHON_PATH="${CAMBENCH_PYTHON_PATH}"
    CAMBENCH_PYTHON_INSTALLED_PATH="${_cambench_bin_to_prefix}/${CAMBENCH_PYTHON_INSTALL_DIR}"
    CAMBENCH_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}")
endif()
add_executable(cambench cli/main.cpp)
target_link_libraries(cambench PRIVATE cambench_cli)

if(CAMBENCH_BUILD_TESTS)
  # One file of tests per command (cli/*_command_test.cpp), running the executable.
  cambench_add_test(cambench_cli_test
    SOURCES cli/cli_main_test.cpp cli/generate_command_test.cpp cli/import_command_test.cpp cli/pc_command_test.cpp
            cli/propagate_command_test.cpp cli/run_command_test.cpp cli/screen_command_test.cpp
            cli/train_command_test.cpp
    LIBS cambench_runner cambench_core_testing)
  target_compile_definitions(cambench_cli_test PRIVATE CAMBENCH_EXE="$<TARGET_FILE:cambench>")
  add_dependencies(cambench_cli_test cambench)

  # Optional oracle: poliastro's Cowell + J2 integration. Skips (exit 77) when poliastro is absent.
  add_test(NAME poliastro_cross_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/oracles/poliastro_cross_check.py
                   $<TARGET_FILE:cambench>)
  set_tests_properties(poliastro_cross_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  # Optional oracle: python3-sgp4, a port of Vallado's SGP4, on the real TLE snapshots.
  add_test(NAME sgp4_cross_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/oracles/sgp4_cross_check.py
                   $<TARGET_FILE:cambench> ${CAMBENCH_DATA_DIR})
  set_tests_properties(sgp4_cross_check PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

if(CAMBENCH_BUILD_BENCHMARKS)
  add_executable(cambench_micro_bench micro/bench_main.cpp micro/propagation_bench.cpp
                 micro/collision_probability_bench.cpp micro/generator_bench.cpp
                 micro/environment_bench.cpp micro/policy_bench.cpp micro/drqn_bench.cpp
                 micro/sgp4_bench.cpp)
  target_link_libraries(cambench_micro_bench PRIVATE cambench_core_testing cambench_scenarios cambench_policies cambench_drqn
                        benchmark::benchmark
                        SUNDIALS::cvode)
  target_compile_definitions(cambench_micro_bench PRIVATE CAMBENCH_DATA_DIR="${CAMBENCH_DATA_DIR}")
  if(CAMBENCH_BUILD_TESTS)
    # Every micro-benchmark once (about 30 s) but the whole 200-episode trainings (a minute each; their
    # smoke size runs): one that reports an error (SkipWithError) fails it.
    add_test(NAME micro_bench_smoke COMMAND cambench_micro_bench --benchmark_min_time=0.000001
             --benchmark_filter=-episodes:200)
    set_tests_properties(micro_bench_smoke PROPERTIES TIMEOUT 300)
    # ... and that failure is seen: a benchmark made to fail makes the run exit 1.
    add_test(NAME micro_bench_errors_fail COMMAND cambench_micro_bench --benchmark_filter=BM_SelfCheckError)
    set_tests_properties(micro_bench_errors_fail PROPERTIES WILL_FAIL TRUE ENVIRONMENT CAMBENCH_BENCH_SELF_CHECK=1)
  endif()
endif()

if(CAMBENCH_BUILD_TESTS)
  add_test(NAME analysis_plot_episodes
           COMMAND bash ${PROJECT_SOURCE_DIR}/analysis/plot_episodes_test.sh $<TARGET_FILE:cambench>
                   ${Python3_EXECUTABLE})
  # The plug-in tutorial shows the example plug-in's files; they must be the files.
  add_test(NAME docs_embedded_files
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/check_embedded_files.py ${PROJECT_SOURCE_DIR}
                   ${PROJECT_SOURCE_DIR}/docs/plugins.md ${PROJECT_SOURCE_DIR}/docs/drqn.md ${PROJECT_SOURCE_DIR}/docs/python.md)
  # The user guide's examples, run as written.
  add_test(NAME docs_guide_examples
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/run_examples.py $<TARGET_FILE:cambench>
                   ${CAMBENCH_DATA_DIR} ${PROJECT_SOURCE_DIR}/docs/guide.md)
  set_tests_properties(docs_guide_examples PROPERTIES TIMEOUT 1200 LABELS end-to-end)
  # The planners beside Space Navigator's published methods on its 20 scenarios (docs/policies.md):
  # nlopt must keep matching or beating the best of them in at least 19, cem in 16.
  add_test(NAME space_navigator_published
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/analysis/space_navigator_published.py
                   --cambench $<TARGET_FILE:cambench> --data ${CAMBENCH_DATA_DIR} --policy nlopt --policy cem
                   --require nlopt=19 --require cem=16)
  set_tests_properties(space_navigator_published PROPERTIES TIMEOUT 300)
  # The paper reproduction, quick, twice: identical outputs, valid figures, tables equal to the CSVs.
  # With MPI built in, the second run is a job of 3 processes (docs/cluster.md).
  if(MPI_CXX_FOUND)
    set(_cambench_reproduce_mpiexec ${MPIEXEC_EXECUTABLE})
  else()
    set(_cambench_reproduce_mpiexec "")
  endif()
  add_test(NAME reproduce_quick
           COMMAND bash ${PROJECT_SOURCE_DIR}/analysis/reproduce_test.sh $<TARGET_FILE:cambench> ${Python3_EXECUTABLE}
                   ${_cambench_reproduce_mpiexec})
  set_tests_properties(reproduce_quick PROPERTIES TIMEOUT 1800 LABELS end-to-end)
  # results/ is what its files say: the study's table from its episodes, the kept models' episodes
  # as recorded (by the release build: an end-to-end comparison, not for the sanitizer's build).
  add_test(NAME results_study
           COMMAND bash ${PROJECT_SOURCE_DIR}/bench/results_test.sh $<TARGET_FILE:cambench> ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/results ${PROJECT_SOURCE_DIR}/analysis)
  set_tests_properties(results_study PROPERTIES TIMEOUT 300 LABELS end-to-end)
  # An MPI job writes the bytes of one process (docs/cluster.md); only with MPI built in.
  if(MPI_CXX_FOUND)
    add_test(NAME cluster_run_mpi
             COMMAND bash ${PROJECT_SOURCE_DIR}/bench/cluster_test.sh $<TARGET_FILE:cambench> ${MPIEXEC_EXECUTABLE})
    set_tests_properties(cluster_run_mpi PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
  else()
    add_test(NAME cluster_run_mpi COMMAND sh -c "echo 'built without MPI (libopenmpi-dev): skipped'; exit 77")
    set_tests_properties(cluster_run_mpi PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  add_test(NAME analysis_training_diagnostics
           COMMAND bash ${PROJECT_SOURCE_DIR}/analysis/training_diagnostics_test.sh $<TARGET_FILE:cambench>
                   ${Python3_EXECUTABLE})
  add_test(NAME analysis_one_decision
           COMMAND bash ${PROJECT_SOURCE_DIR}/analysis/one_decision_test.sh $<TARGET_FILE:cambench>
                   ${Python3_EXECUTABLE})
  add_test(NAME analysis_drqn_ablation
           COMMAND bash ${PROJECT_SOURCE_DIR}/analysis/drqn_ablation_test.sh $<TARGET_FILE:cambench>
                   ${Python3_EXECUTABLE})
  add_test(NAME analysis_plot_trajectory
           COMMAND bash ${PROJECT_SOURCE_DIR}/analysis/plot_trajectory_test.sh $<TARGET_FILE:cambench>
                   ${Python3_EXECUTABLE})
endif()

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_runner_test
    SOURCES runner/statistics_test.cpp runner/reports_test.cpp runner/runner_test.cpp
    LIBS cambench_runner cambench_core_testing)
  # The runner's own tests also check its private pieces (the reports).
  target_include_directories(cambench_runner_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/runner)
endif()
