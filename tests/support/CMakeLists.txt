# Helpers shared by test binaries. An OBJECT library, so the replaced operator new is always linked.
add_library(ambidex_test_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(ambidex_test_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(ambidex_test_allocation_counter PRIVATE ${AMBIDEX_WARNINGS} -Wno-mismatched-new-delete)

# RunAmbidex(): runs this build tree's `ambidex` from command-line tests.
add_library(ambidex_test_run_tool STATIC run_tool.cpp)
target_include_directories(ambidex_test_run_tool PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(ambidex_test_run_tool PRIVATE ${AMBIDEX_WARNINGS})
target_compile_definitions(ambidex_test_run_tool PRIVATE AMBIDEX_BINARY_DIR="${PROJECT_BINARY_DIR}")
# Every test that runs the tool is built after it.
add_dependencies(ambidex_test_run_tool ambidex)
