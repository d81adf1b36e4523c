add_library(cambench_scenarios
  cdm.cpp
  generator.cpp
  importers.cpp
  scenario.cpp
  space_navigator.cpp
  text_file.cpp
)
add_library(cambench::scenarios ALIAS cambench_scenarios)
target_include_directories(cambench_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(cambench_scenarios PUBLIC cambench_core PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(cambench_scenarios PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME scenarios)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_scenarios_test
    SOURCES cdm_test.cpp generator_test.cpp scenario_test.cpp space_navigator_test.cpp two_body_scoring_test.cpp
            tle_import_test.cpp
    LIBS cambench_scenarios)
endif()
