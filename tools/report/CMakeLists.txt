# ambidex_report: the `ambidex demo` report (analysis of a recorded run, SVG plots written by a
# small dependency-free writer, summary.json).
ambidex_library(NAME ambidex_report SHARED EXPORT_NAME report
  SOURCES svg_plot.cpp demo_report.cpp demo_sweep.cpp process_usage.cpp
  DEPS ambidex_model ambidex_scene nlohmann_json::nlohmann_json fmt::fmt Eigen3::Eigen)
