if(TARGET ambidex_model)
  ambidex_benchmark(NAME collision_bench SOURCES collision_bench.cpp DEPS ambidex_collision)
endif()
