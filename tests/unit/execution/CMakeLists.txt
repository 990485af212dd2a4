ambidex_test(NAME execution_test
  SOURCES trajectory_follower_test.cpp cspace_delta_test.cpp armar3_execution_test.cpp
    path_executor_test.cpp
  DEPS ambidex_execution ambidex_simulation)
# Own binary: it links the operator new counter (tests/support).
ambidex_test(NAME execution_allocation_test SOURCES update_allocation_test.cpp
  DEPS ambidex_execution ambidex_test_allocation_counter)
