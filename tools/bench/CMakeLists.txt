# ambidex_bench: what the `ambidex bench` commands share: statistics, the progress bar, and the
# MotionBenchMaker problem set (loader, runner on the sphere backend, optional OMPL peer).
ambidex_library(NAME ambidex_bench SHARED EXPORT_NAME bench
  SOURCES statistics.cpp progress.cpp mbm_problems.cpp mbm_runner.cpp ik_goals.cpp grasp_sweep.cpp
  DEPS ambidex_sphere_collision ambidex_planning ambidex_model ambidex_collision ambidex_report
    nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)

# The optional OMPL peer (`bench mbm|plan --peer ompl`): only when OMPL and the Boost libraries it
# links against are found. OMPL's headers are included as system headers (-Werror).
if(ompl_FOUND OR OMPL_FOUND)
  find_package(Boost QUIET COMPONENTS serialization filesystem system)
  if(Boost_FOUND)
    target_sources(ambidex_bench PRIVATE ompl_rrt.cpp ompl_peer.cpp plan_peer.cpp)
    target_include_directories(ambidex_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
    target_link_libraries(ambidex_bench PRIVATE ${OMPL_LIBRARIES} Boost::serialization
      Boost::filesystem Boost::system)
    target_compile_definitions(ambidex_bench PUBLIC AMBIDEX_HAVE_OMPL=1)
  endif()
endif()
