# Kinematics benchmarks; orocos-kdl's solvers run as peers in the same binary when found.
ambidex_benchmark(NAME model_bench SOURCES model_bench.cpp DEPS ambidex_model)
if(AMBIDEX_BUILD_BENCHMARKS AND orocos_kdl_FOUND)
  target_include_directories(model_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(model_bench PRIVATE ${orocos_kdl_LIBRARIES})
  target_compile_definitions(model_bench PRIVATE AMBIDEX_HAVE_KDL=1)
endif()
