// The compile unit that builds the test programs' precompiled header (CMakeLists.txt); the
// program links gtest_main and is never run.
