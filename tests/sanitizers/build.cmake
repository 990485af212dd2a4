# Initial cache of build-asan/ and build-tsan/ (`tools/scripts/test.sh --asan/--tsan`, cmake -C;
# the script gives AMBIDEX_SANITIZE). -O1 -g1 compile faster than -O2 -g and keep the reports'
# line numbers; NDEBUG as in the normal build, so the same code is tested.
set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG" CACHE STRING "")
# The Google Benchmark targets are no tests.
set(AMBIDEX_BUILD_BENCHMARKS OFF CACHE BOOL "")
# Nor are the OMPL / orocos-kdl peers part of what is tested: their compile units (OMPL's and
# Boost's headers) are a minute of the sanitizer build, and their tests are guarded.
set(AMBIDEX_WITH_PEERS OFF CACHE BOOL "")
