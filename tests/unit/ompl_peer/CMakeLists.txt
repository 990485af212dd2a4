# The OMPL peer of `ambidex bench mbm --peer ompl` (only when it is built).
if(ompl_FOUND OR OMPL_FOUND)
  ambidex_test(NAME ompl_peer_test SOURCES ompl_peer_test.cpp DEPS ambidex_bench)
  add_dependencies(ompl_peer_test ambidex)
endif()
