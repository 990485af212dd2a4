# ambidex_bench: what the `ambidex bench` commands share: statistics, the progress bar, and the
# MotionBenchMaker problem set (loader, runner on the sphere backend, optional OMPL peer).
ambidex_library(NAME ambidex_bench SHARED EXPORT_NAME bench
  SOURCES statistics.cpp progress.cpp mbm_problems.cpp mbm_runner.cpp
  DEPS ambidex_sphere_collision ambidex_planning ambidex_model nlohmann_json::nlohmann_json
    fmt::fmt)
