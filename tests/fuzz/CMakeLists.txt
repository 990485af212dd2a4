# Fuzz targets (docs/fuzzing.md). Each *_fuzz.cpp defines LLVMFuzzerTestOneInput for one parser.
# In a normal build each is linked with replay_main.cpp into fuzz_replay_<name>, and a ctest
# replays the kept corpus (corpus/<name>/) and the seeds that make_seeds.py writes from the
# repository's files, so every input the fuzzers found stays a regression test. With AMBIDEX_FUZZ
# (clang, tools/scripts/fuzz.sh) each is linked with libFuzzer into fuzz_<name> instead.
option(AMBIDEX_FUZZ "Build the fuzz targets with libFuzzer (clang)" OFF)

set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
if(NOT AMBIDEX_FUZZ)
  add_library(ambidex_fuzz_replay_main OBJECT replay_main.cpp)
  target_include_directories(ambidex_fuzz_replay_main PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(ambidex_fuzz_replay_main PRIVATE ${AMBIDEX_WARNINGS})
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME Fuzz.seeds COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.py
    ${seeds} ${AMBIDEX_BUILD_PLUGIN_DIR})
  set_tests_properties(Fuzz.seeds PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)
endif()

# ambidex_fuzz_target(NAME <name> DEPS ...)
function(ambidex_fuzz_target)
  cmake_parse_arguments(A "" "NAME" "DEPS" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${A_NAME}_fuzz.cpp)
  if(AMBIDEX_FUZZ)
    set(target fuzz_${A_NAME})
    add_executable(${target} ${source})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_replay_${A_NAME})
    add_executable(${target} ${source} $<TARGET_OBJECTS:ambidex_fuzz_replay_main>)
    add_test(NAME Fuzz.replay_${A_NAME}
      COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${A_NAME} ${seeds}/${A_NAME})
    set_tests_properties(Fuzz.replay_${A_NAME} PROPERTIES TIMEOUT 300 LABELS fuzz
      FIXTURES_REQUIRED fuzz_seeds)
  endif()
  target_compile_options(${target} PRIVATE ${AMBIDEX_WARNINGS})
  target_compile_definitions(${target} PRIVATE AMBIDEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE ${A_DEPS})
endfunction()

ambidex_fuzz_target(NAME graph DEPS ambidex_framework)
ambidex_fuzz_target(NAME scene DEPS ambidex_scene)
ambidex_fuzz_target(NAME urdf DEPS ambidex_model)
ambidex_fuzz_target(NAME codec DEPS ambidex_framework)
ambidex_fuzz_target(NAME elf DEPS ambidex_framework)
ambidex_fuzz_target(NAME mbm DEPS ambidex_bench)
ambidex_fuzz_target(NAME recording DEPS ambidex_recording nlohmann_json::nlohmann_json)
