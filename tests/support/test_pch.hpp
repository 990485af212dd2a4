// The headers most test units include, precompiled once for every test program
// (tests/support/CMakeLists.txt). Marked as a system header, as these headers are when a unit
// includes them itself: without it, GCC 12 reports its own false -Warray-bounds inside
// libstdc++'s string code inlined into the tests.
#pragma GCC system_header

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
