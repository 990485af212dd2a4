# Google Benchmark of the planning core (synthetic problems) and, with the kinematics library,
# of the IK solver on ARMAR-III. Run under the build lock: the machine is shared.
ambidex_benchmark(NAME planning_bench SOURCES planning_bench.cpp ik_bench.cpp
  DEPS ambidex_planning ambidex_model)

# mbm_probe: where `bench mbm`'s state checks go (planning, smoothing, fine re-check) and how
# many heap allocations a problem costs (the counting operator new); a diagnostic, not a timed
# test.
add_executable(mbm_probe mbm_probe.cpp $<TARGET_OBJECTS:ambidex_test_allocation_counter>)
target_compile_options(mbm_probe PRIVATE ${AMBIDEX_WARNINGS})
target_include_directories(mbm_probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mbm_probe PRIVATE ambidex_bench)
target_compile_definitions(mbm_probe PRIVATE AMBIDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
