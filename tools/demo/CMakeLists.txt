# ambidex_demo: one run of the grasping scenario in this process (the demo graph, its report and
# optionally an MCAP recording), shared by `ambidex demo` and `ambidex bench grasp`; the scene is checked first as
# `ambidex plan` checks it (ambidex_planning's CheckScene).
ambidex_library(NAME ambidex_demo SHARED EXPORT_NAME demo
  SOURCES demo_runner.cpp data_path.cpp
  DEPS ambidex_framework ambidex_report ambidex_model ambidex_scene
  PRIVATE_DEPS ambidex_planning ambidex_recording spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
# The data folder of a build-tree tool (data_path.hpp); an installed one reads share/ambidex.
target_compile_definitions(ambidex_demo PRIVATE AMBIDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots ${PROJECT_SOURCE_DIR}/scenes
  DESTINATION ${CMAKE_INSTALL_DATADIR}/ambidex)
