// The restart delays of `ambidex launch` (tools/ambidex/restart_backoff.hpp), on given run
// durations: no clock is read, so the schedule is the same on any machine.
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "tools/ambidex/restart_backoff.hpp"

namespace ambidex::tools {
namespace {

using namespace std::chrono_literals;

TEST(RestartBackoff, DoublesForFailuresInARowUpToItsBound) {
  RestartBackoff backoff;
  std::vector<std::chrono::milliseconds> delays;
  for (int i = 0; i < 8; ++i)
    delays.push_back(backoff.Next(10ms));  // a process that fails at once, eight times
  const std::vector<std::chrono::milliseconds> expected = {200ms,  400ms,  800ms,  1600ms,
                                                           3200ms, 5000ms, 5000ms, 5000ms};
  EXPECT_EQ(delays, expected);
}

TEST(RestartBackoff, AStableRunStartsAgainFromTheFirstDelay) {
  RestartBackoff backoff({.first = 100ms, .max = 1000ms, .stable = 2000ms});
  EXPECT_EQ(backoff.Next(0ms), 100ms);
  EXPECT_EQ(backoff.Next(1999ms), 200ms);  // not stable yet: the delay keeps growing
  EXPECT_EQ(backoff.Next(2000ms), 100ms);  // ran long enough: a fresh start
  EXPECT_EQ(backoff.Next(5ms), 200ms);
  EXPECT_EQ(backoff.Next(5ms), 400ms);
  EXPECT_EQ(backoff.Next(5ms), 800ms);
  EXPECT_EQ(backoff.Next(5ms), 1000ms);
  EXPECT_EQ(backoff.Next(1h), 100ms);
}

}  // namespace
}  // namespace ambidex::tools
