# Ambidex: planning and execution of grasping motions on a humanoid robot.
cmake_minimum_required(VERSION 3.22)
# The default build's flags, set before project() so that a build folder's own choice stays:
# -g1 keeps the line tables (backtraces, profiles, sanitizer reports) and compiles the Eigen-heavy
# units about a third faster than -g; configure with "-O2 -g -DNDEBUG" for a debugger's variables.
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "RelWithDebInfo C flags")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "RelWithDebInfo C++ flags")
project(Ambidex VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(AMBIDEX_BUILD_TESTS "Build unit and system tests" ON)
option(AMBIDEX_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)
option(AMBIDEX_WITH_PEERS "Build the OMPL / orocos-kdl benchmark peers if found" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AmbidexHelpers)
include(AmbidexSanitizers)

# ---- dependencies (Debian 12 packages; see README.md) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(ccd REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG COMPONENTS tbb)
find_package(CycloneDDS REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(tinyxml2 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(spdlog REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(zstd REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(lz4 REQUIRED IMPORTED_TARGET liblz4)
if(AMBIDEX_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  enable_testing()
  include(GoogleTest)
endif()
if(AMBIDEX_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
endif()
if(AMBIDEX_WITH_PEERS)
  find_package(ompl QUIET)
  find_package(orocos_kdl QUIET)
endif()

# Plugins are installed here and found here by default (after AMBIDEX_PLUGIN_PATH).
set(AMBIDEX_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/ambidex/plugins)
# In the build tree every plugin lands in one folder so `ambidex` finds them without installing.
set(AMBIDEX_BUILD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)
# Where a plugin's IDL finds the framework's ("framework/msgs/common.idl"), ambidex_add_messages.
set(AMBIDEX_IDL_INCLUDE_DIR ${PROJECT_SOURCE_DIR})

add_subdirectory(framework)
add_subdirectory(components)
add_subdirectory(plugins)
add_subdirectory(tools)
if(AMBIDEX_BUILD_TESTS)
  add_subdirectory(tests)
endif()

include(AmbidexInstall)
