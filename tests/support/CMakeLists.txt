# Helpers shared by test binaries. An OBJECT library, so the replaced operator new is always linked.
add_library(ambidex_test_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(ambidex_test_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(ambidex_test_allocation_counter PRIVATE ${AMBIDEX_WARNINGS} -Wno-mismatched-new-delete)
