# Plugin load time and parse + validate of a generated 200-component graph.
ambidex_benchmark(NAME graph_bench SOURCES graph_bench.cpp DEPS ambidex_framework)
add_dependencies(graph_bench ambidex_example)
