# The Python package `cambench` (docs/python.md): the extension module _native, built on the same
# libraries as the command line, and the pure-Python layer around it, copied beside it so that
# build/<preset>/python is importable (PYTHONPATH) as it stands.
pybind11_add_module(cambench_python_native MODULE NO_EXTRAS native/module.cpp native/environments.cpp
                    native/policies.cpp native/banks.cpp)
set_target_properties(cambench_python_native PROPERTIES OUTPUT_NAME _native
                      LIBRARY_OUTPUT_DIRECTORY ${CAMBENCH_PYTHON_PATH}/cambench)
target_include_directories(cambench_python_native PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/native)
target_link_libraries(cambench_python_native PRIVATE cambench_cli cambench_runner cambench_policies
                      cambench_scenarios cambench_core)

set(CAMBENCH_PYTHON_SOURCES __init__.py __main__.py spaces.py envs.py policies.py render.py run.py sb3.py)
set(_copied)
foreach(f IN LISTS CAMBENCH_PYTHON_SOURCES)
  add_custom_command(OUTPUT ${CAMBENCH_PYTHON_PATH}/cambench/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/cambench/${f}
                             ${CAMBENCH_PYTHON_PATH}/cambench/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cambench/${f})
  list(APPEND _copied ${CAMBENCH_PYTHON_PATH}/cambench/${f})
endforeach()
add_custom_target(cambench_python ALL DEPENDS ${_copied} cambench_python_native)

# cmake --install: the package under <prefix>/${CAMBENCH_PYTHON_INSTALL_DIR}, where the installed
# `cambench` binary looks for it (bench/cli/run_command.cpp). `pip install .` builds the same package
# through setup.py instead.
install(TARGETS cambench_python_native LIBRARY DESTINATION ${CAMBENCH_PYTHON_INSTALL_DIR}/cambench
        COMPONENT python)
list(TRANSFORM CAMBENCH_PYTHON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/cambench/ OUTPUT_VARIABLE _sources)
install(FILES ${_sources} DESTINATION ${CAMBENCH_PYTHON_INSTALL_DIR}/cambench COMPONENT python)

if(CAMBENCH_BUILD_TESTS)
  set(_test_env PYTHONDONTWRITEBYTECODE=1 PYTHONPATH=${CAMBENCH_PYTHON_PATH} CAMBENCH_EXE=$<TARGET_FILE:cambench>
                CAMBENCH_DATA_DIR=${CAMBENCH_DATA_DIR})
  if(CAMBENCH_SANITIZE)
    # The interpreter is not instrumented: the sanitizers' runtimes must be loaded before it, and what
    # Python itself keeps at exit is not ours to report as a leak.
    set(_preload)
    foreach(runtime IN ITEMS address:libasan.so undefined:libubsan.so)
      string(REPLACE ":" ";" runtime ${runtime})
      list(GET runtime 0 sanitizer)
      list(GET runtime 1 library)
      if(CAMBENCH_SANITIZE MATCHES ${sanitizer})
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${library} OUTPUT_VARIABLE path
                        OUTPUT_STRIP_TRAILING_WHITESPACE)
        list(APPEND _preload ${path})
      endif()
    endforeach()
    string(JOIN ":" _preload ${_preload})
    list(APPEND _test_env LD_PRELOAD=${_preload} ASAN_OPTIONS=detect_leaks=0)
  endif()
  # The package's tests (unittest), each file a ctest entry, with this build's package first on the path.
  foreach(t IN ITEMS test_banks test_env test_vector_env test_policies test_bad_input test_gymnasium test_sb3)
    add_test(NAME python_${t} COMMAND ${Python3_EXECUTABLE} -m unittest -v ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_${t} PROPERTIES ENVIRONMENT "${_test_env}" TIMEOUT 900)
  endforeach()
  if(CAMBENCH_SANITIZE)
    return()  # the examples and timings below exercise no code the tests above do not
  endif()
  # The package installed by pip into a venv and by cmake --install, then used outside this tree.
  add_test(NAME python_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                   ${Python3_EXECUTABLE})
  set_tests_properties(python_install PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  # The PyTorch examples (python/examples/), run as a user runs them; skipped without python3-torch.
  add_test(NAME python_examples COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/examples_test.py)
  set_tests_properties(python_examples PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CAMBENCH_PYTHON_PATH}")
  # The Python package's costs (bench/python_env_bench.py) at smoke sizes: the script runs and its figures are numbers.
  add_test(NAME python_env_bench_smoke COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python_env_bench.py --quick)
  set_tests_properties(python_env_bench_smoke PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${CAMBENCH_PYTHON_PATH}")
endif()
