# The plug-in SDK: what a policy author needs and nothing of the built-ins (the Policy interface, the
# registry and spec strings, the plug-in entry, the episode loop, the conformance checks). Installed
# as a component of its own (`cmake --install BUILD --component sdk`) with core and scenarios.
add_library(cambench_sdk conformance.cpp environment_batch.cpp episode.cpp plugin.cpp registry.cpp)
add_library(cambench::sdk ALIAS cambench_sdk)
target_include_directories(cambench_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The conformance checks play generated scenarios.
target_link_libraries(cambench_sdk PUBLIC cambench_env ${CMAKE_DL_LIBS} PRIVATE cambench_scenarios)
set_target_properties(cambench_sdk PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sdk)

if(CAMBENCH_BUILD_TESTS)
  cambench_add_test(cambench_sdk_test
    SOURCES environment_batch_test.cpp environment_conformance_test.cpp episode_test.cpp registry_test.cpp
    LIBS cambench_policies cambench_drqn cambench_scenarios cambench_core_testing)
endif()
