# tools/scripts/benchmarks_md.py (docs/benchmarks.md from the bench --json outputs) on fixture
# entries: the page it renders, its refusal of a broken entry, and `record` with a stand-in tool.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME benchmarks_md_test
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks_md_test.py
    ${PROJECT_SOURCE_DIR}/tools/scripts/benchmarks_md.py ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
set_tests_properties(benchmarks_md_test PROPERTIES LABELS "docs" TIMEOUT 60)
