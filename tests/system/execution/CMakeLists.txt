# The Execution component over DDS in one process: with the simulation component (a path to
# SUCCEEDED; bad requests FAILED) and alone (lost joint states stop the arm).
ambidex_test(NAME execution_component_test SOURCES execution_component_test.cpp
  DEPS ambidex_execution_component ambidex_simulation_component TIMEOUT 90)
