# The DDS system-test library (Ambidex::testing): child processes on a private domain id,
# endpoint discovery, topic probes. Installed with the framework (cmake/AmbidexInstall.cmake
# exports it with the headers) for users' own system tests.
ambidex_library(NAME ambidex_testing SHARED SOURCES process.cpp system_test.cpp
  DEPS ambidex_framework EXPORT_NAME testing)
# In lib/ of the build tree as in the installed prefix, so that it finds the `ambidex` of its own
# tree at ../bin/ambidex without a path compiled in.
set_target_properties(ambidex_testing PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_link_libraries(ambidex_testing PRIVATE ${CMAKE_DL_LIBS})
