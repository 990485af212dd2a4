# The planner registry (framework/plugin/planner_registry, the optional ambidex_planners_v1 entry
# point), the built-in ambidex_planners plugin, a third-party test plugin ("acme::via_point") in
# its own folder, and `ambidex plan --planner` / `ambidex plugins` end to end.
if(TARGET ambidex_planning AND TARGET ambidex_planners)
  include(AmbidexPlugin)
  set(planner_test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
  set(planner_bad_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/bad_plugins)
  ambidex_add_plugin(NAME acme_planners
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_plugins/via_point_planner.cpp
    DEPS ambidex_planning OUTPUT_DIRECTORY ${planner_test_plugin_dir} NO_INSTALL)
  target_include_directories(acme_planners PRIVATE ${PROJECT_SOURCE_DIR})
  ambidex_add_plugin(NAME future_planner_abi
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bad_plugins/future_planner_abi.cpp
    OUTPUT_DIRECTORY ${planner_bad_plugin_dir} NO_INSTALL)

  ambidex_test(NAME planner_registry_test SOURCES planner_registry_test.cpp
    DEPS ambidex_framework ambidex_planning)
  target_compile_definitions(planner_registry_test PRIVATE
    AMBIDEX_PLANNER_TEST_PLUGIN_DIR="${planner_test_plugin_dir}"
    AMBIDEX_PLANNER_BAD_PLUGIN_DIR="${planner_bad_plugin_dir}"
    AMBIDEX_BUILD_PLUGIN_DIR="${AMBIDEX_BUILD_PLUGIN_DIR}")
  add_dependencies(planner_registry_test acme_planners future_planner_abi ambidex_planners)
  if(TARGET ambidex_example)
    add_dependencies(planner_registry_test ambidex_example)
  endif()

  ambidex_test(NAME planner_cli_test SOURCES planner_cli_test.cpp
    DEPS nlohmann_json::nlohmann_json ambidex_test_run_tool)
  target_compile_definitions(planner_cli_test PRIVATE
    AMBIDEX_PLANNER_TEST_PLUGIN_DIR="${planner_test_plugin_dir}")
  add_dependencies(planner_cli_test acme_planners ambidex_planners ambidex)
endif()
