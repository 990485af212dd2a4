# Sphere collision backend and the MotionBenchMaker benchmark (data, loader, planned paths).
ambidex_test(NAME mbm_sphere_collision_test SOURCES sphere_collision_test.cpp
  DEPS ambidex_sphere_collision ambidex_bench ambidex_test_allocation_counter)
ambidex_test(NAME mbm_clearance_test SOURCES clearance_test.cpp DEPS ambidex_bench)
ambidex_test(NAME mbm_bench_test SOURCES mbm_bench_test.cpp DEPS ambidex_bench)
ambidex_test(NAME mbm_segment_test SOURCES segment_test.cpp DEPS ambidex_bench)
ambidex_test(NAME mbm_simd_test SOURCES simd_test.cpp DEPS ambidex_bench)
