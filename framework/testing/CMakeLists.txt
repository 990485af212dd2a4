# The DDS system-test library (Ambidex::testing): child processes on a private domain id,
# endpoint discovery, topic probes. Installed with the framework for users' own system tests.
ambidex_library(NAME ambidex_testing SHARED SOURCES process.cpp system_test.cpp
  DEPS ambidex_framework EXPORT_NAME testing)
target_compile_definitions(ambidex_testing PRIVATE
  AMBIDEX_TESTING_BUILD_EXE="${PROJECT_BINARY_DIR}/bin/ambidex"
  AMBIDEX_TESTING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS ambidex_testing LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES process.hpp system_test.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ambidex/framework/testing)
