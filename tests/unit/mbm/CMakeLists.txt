# Sphere collision backend and the MotionBenchMaker benchmark (data, loader, planned paths).
if(TARGET ambidex_bench)
  ambidex_test(NAME mbm_sphere_collision_test SOURCES sphere_collision_test.cpp
    DEPS ambidex_sphere_collision ambidex_bench)
  # It replaces the global operator new/delete (malloc/free) to count allocations; GCC 12 flags
  # the inlined pairs as mismatched although both sides are the replacements.
  target_compile_options(mbm_sphere_collision_test PRIVATE -Wno-mismatched-new-delete)
  ambidex_test(NAME mbm_bench_test SOURCES mbm_bench_test.cpp DEPS ambidex_bench)
endif()
