ambidex_test(NAME mcap_test SOURCES mcap_test.cpp DEPS ambidex_mcap)
ambidex_test(NAME mcap_allocation_test SOURCES mcap_allocation_test.cpp
  DEPS ambidex_mcap ambidex_test_allocation_counter)
ambidex_test(NAME cdr_test SOURCES cdr_test.cpp DEPS ambidex_framework ambidex_test_allocation_counter)
ambidex_test(NAME mcap_mutation_test SOURCES mcap_mutation_test.cpp DEPS ambidex_mcap ambidex_framework)
