# The planner registry (framework/runtime/plugin/planner_registry, the optional
# ambidex_planners_v2 entry point), the built-in ambidex_planners plugin, a third-party test
# plugin ("acme::via_point") in its own folder, and `ambidex plan --planner` / `ambidex plugins`
# end to end.
include(AmbidexPlugin)
set(planner_test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
set(planner_bad_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/bad_plugins)
ambidex_add_plugin(NAME acme_planners
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_plugins/via_point_planner.cpp
  DEPS ambidex_planning OUTPUT_DIRECTORY ${planner_test_plugin_dir} NO_INSTALL)
target_include_directories(acme_planners PRIVATE ${PROJECT_SOURCE_DIR})
# Planner tables of another ABI version / generation / layout fingerprint.
set(planner_bad_plugins future_planner_abi v1_planners wrong_planner_fingerprint)
foreach(p ${planner_bad_plugins})
  ambidex_add_plugin(NAME ${p} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bad_plugins/${p}.cpp
    OUTPUT_DIRECTORY ${planner_bad_plugin_dir} NO_INSTALL)
endforeach()

ambidex_test(NAME planner_registry_test SOURCES planner_registry_test.cpp
  DEPS ambidex_framework ambidex_planning)
target_compile_definitions(planner_registry_test PRIVATE
  AMBIDEX_PLANNER_TEST_PLUGIN_DIR="${planner_test_plugin_dir}"
  AMBIDEX_PLANNER_BAD_PLUGIN_DIR="${planner_bad_plugin_dir}"
  AMBIDEX_BUILD_PLUGIN_DIR="${AMBIDEX_BUILD_PLUGIN_DIR}")
add_dependencies(planner_registry_test acme_planners ${planner_bad_plugins} ambidex_planners)
add_dependencies(planner_registry_test ambidex_example)

ambidex_test(NAME planner_cli_test SOURCES planner_cli_test.cpp
  DEPS nlohmann_json::nlohmann_json ambidex_test_run_tool)
target_compile_definitions(planner_cli_test PRIVATE
  AMBIDEX_PLANNER_TEST_PLUGIN_DIR="${planner_test_plugin_dir}")
add_dependencies(planner_cli_test acme_planners ambidex_planners ambidex)
