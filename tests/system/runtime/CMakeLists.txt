# Multi-process system tests of the runtime, written with the system-test library
# (framework/runtime/testing). They run the `ambidex` tool and the example plugin.
ambidex_test(NAME runtime_system_test SOURCES talker_listener_test.cpp
  DEPS ambidex_framework ambidex_testing TIMEOUT 120)
add_dependencies(runtime_system_test ambidex ambidex_example)
# The same graph secured with DDS Security (ambidex security init, Cyclone's plugins).
ambidex_test(NAME secure_graph_test SOURCES secure_graph_test.cpp
  DEPS ambidex_framework ambidex_testing ambidex_test_run_tool TIMEOUT 240)
add_dependencies(secure_graph_test ambidex ambidex_example)
