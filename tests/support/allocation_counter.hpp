#pragma once
/// @file
/// Proves that hot paths do not allocate: a test binary that links
/// `ambidex_test_allocation_counter` gets a replaced global operator new that counts every call
/// (all threads). A test reads the count before and after the code under test:
/// @code
///   const long before = ambidex::test_support::AllocationCount();
///   follower.Update(q, dt, v);
///   EXPECT_EQ(ambidex::test_support::AllocationCount() - before, 0);
/// @endcode

namespace ambidex::test_support {

/// Number of calls to global operator new / new[] (nothrow too) since the program started.
long AllocationCount();

}  // namespace ambidex::test_support
