#pragma once
/// @file
/// How many samples this thread has written through any WriterBase. The executor reads it
/// around its dispatches: a reader of this process can only have become ready during a dispatch
/// through a write made by that dispatch (or by another thread, which the next waitset wait
/// sees, read conditions being level-triggered), so a drain pass is needed only after a pass
/// whose callbacks wrote. Internal to the runtime; not part of the component API.
#include <cstdint>

namespace ambidex::transport {

/// Samples written by the calling thread so far (wraps; compare for inequality only).
std::uint64_t WritesOnThisThread() noexcept;

}  // namespace ambidex::transport
