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

# The flags of every test program (ambidex_test): warnings, line tables only (-g1: the build's -g
# costs a third of a test unit's compile time, and gtest reports file:line without it), the source
# and build folders, and the libraries its precompiled header includes. -Winvalid-pch makes a unit
# that could not use the header an error, so the header cannot silently stop being used.
add_library(ambidex_test_base INTERFACE)
target_compile_options(ambidex_test_base INTERFACE ${AMBIDEX_WARNINGS} -g1 -Winvalid-pch)
target_compile_definitions(ambidex_test_base INTERFACE
  AMBIDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AMBIDEX_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(ambidex_test_base INTERFACE GTest::gtest GTest::gmock Eigen3::Eigen fmt::fmt
  nlohmann_json::nlohmann_json)

# The headers most test units include (test_pch.hpp), parsed once for all test programs
# (REUSE_FROM): about a fifth of a test unit's compile time. An executable, so it is compiled as position-independent
# executable code like the programs that reuse it; it is never run.
add_executable(ambidex_test_pch pch_anchor.cpp)
target_link_libraries(ambidex_test_pch PRIVATE ambidex_test_base GTest::gtest_main)
target_precompile_headers(ambidex_test_pch PRIVATE test_pch.hpp)
