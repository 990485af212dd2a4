# $(env NAME) / $(env NAME DEFAULT) substitution in graphs (framework/runtime/graph), both syntaxes.
ambidex_test(NAME graph_env_test SOURCES graph_env_test.cpp DEPS ambidex_framework)
