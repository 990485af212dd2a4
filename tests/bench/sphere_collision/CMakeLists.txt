# The sphere backend's state and edge checks on the MotionBenchMaker Panda problems: one state,
# an edge state by state, and the same edge through the batched SegmentValid (same answers).
# Run: build/tests/bench/sphere_collision/sphere_collision_bench
ambidex_benchmark(NAME sphere_collision_bench SOURCES sphere_collision_bench.cpp
  DEPS ambidex_bench ambidex_sphere_collision)
