# `ambidex bench grasp`'s figures: the failure classes and the per-family figures on hand-made
# runs (no simulation), and the command on a few generated scenes (tests/system/grasp_bench/).
ambidex_test(NAME grasp_sweep_test SOURCES grasp_sweep_test.cpp
  DEPS ambidex_bench nlohmann_json::nlohmann_json)
