# Google Benchmark of the planning core (synthetic problems) and, with the kinematics library,
# of the IK solver on ARMAR-III. Run under the build lock: the machine is shared.
ambidex_benchmark(NAME planning_bench SOURCES planning_bench.cpp DEPS ambidex_planning)
if(TARGET ambidex_model AND TARGET planning_bench)
  target_sources(planning_bench PRIVATE ik_bench.cpp)
  target_link_libraries(planning_bench PRIVATE ambidex_model)
endif()
