ambidex_test(NAME execution_test
  SOURCES trajectory_follower_test.cpp cspace_delta_test.cpp armar3_execution_test.cpp
    path_executor_test.cpp marker_calibration_test.cpp gaze_controller_test.cpp
  DEPS ambidex_execution ambidex_simulation)
# Own binary: it links the operator new counter (tests/support).
ambidex_test(NAME execution_allocation_test SOURCES update_allocation_test.cpp
  DEPS ambidex_execution ambidex_test_allocation_counter)
# The experiments of issue 5 (fig. 8, robustness, fig. 9): closed loops of the Simulator, the
# perception library and the PathExecutor, without DDS. The harness is one static library.
add_library(ambidex_execution_closed_loop STATIC closed_loop.cpp)
target_compile_options(ambidex_execution_closed_loop PRIVATE ${AMBIDEX_WARNINGS})
target_compile_definitions(ambidex_execution_closed_loop PRIVATE
  AMBIDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ambidex_execution_closed_loop PUBLIC ambidex_execution ambidex_simulation
  ambidex_perception ambidex_scene PRIVATE yaml-cpp)
ambidex_test(NAME execution_experiments_test SOURCES experiments_test.cpp
  DEPS ambidex_execution_closed_loop)
ambidex_test(NAME execution_fig9_test SOURCES fig9_test.cpp
  DEPS ambidex_execution_closed_loop ambidex_planning SLOW)
