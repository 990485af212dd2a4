# The `ambidex` executable. Every tools/ambidex/command_*.cpp is one subcommand (see command.hpp).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/command_*.cpp)
add_executable(ambidex main.cpp ${command_sources})
target_compile_options(ambidex PRIVATE ${AMBIDEX_WARNINGS})
target_include_directories(ambidex PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ambidex PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
# The libraries the commands use.
target_link_libraries(ambidex PRIVATE ambidex_framework ambidex_model ambidex_scene
  ambidex_collision ambidex_planning ambidex_simulation ambidex_sphere_collision ambidex_bench
  ambidex_perception ambidex_execution ambidex_reactive ambidex_grasp_task ambidex_report
  ambidex_demo ambidex_scene_generator ambidex_recording)
set_target_properties(ambidex PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_executable(Ambidex::ambidex ALIAS ambidex)
# Installed and exported by cmake/AmbidexInstall.cmake.
