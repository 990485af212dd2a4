# The worked example of docs/system-tests.md, written with the system-test library.
ambidex_test(NAME guide_system_test SOURCES guide_test.cpp
  DEPS ambidex_framework ambidex_testing TIMEOUT 120)
add_dependencies(guide_system_test ambidex ambidex_example)
