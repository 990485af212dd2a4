# Peers in the same binary: Ambidex's IkSolver against orocos-kdl's ChainIkSolverPos_NR_JL on the
# same random reachable poses of ARMAR-III (only when orocos-kdl is found).
if(orocos_kdl_FOUND)
  ambidex_benchmark(NAME ik_peer_bench SOURCES ik_peer_bench.cpp DEPS ambidex_planning ambidex_model)
  target_include_directories(ik_peer_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(ik_peer_bench PRIVATE ${orocos_kdl_LIBRARIES})
  target_compile_definitions(ik_peer_bench PRIVATE AMBIDEX_HAVE_KDL=1)
endif()
