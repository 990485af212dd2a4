# The DDS system-test library (Ambidex::testing): child processes on a private domain id,
# endpoint discovery, topic probes. Installed with the framework (cmake/AmbidexInstall.cmake
# exports it with the headers) for users' own system tests.
ambidex_library(NAME ambidex_testing SHARED SOURCES process.cpp system_test.cpp
  DEPS ambidex_framework EXPORT_NAME testing)
target_compile_definitions(ambidex_testing PRIVATE
  AMBIDEX_TESTING_BUILD_EXE="${PROJECT_BINARY_DIR}/bin/ambidex"
  AMBIDEX_TESTING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
