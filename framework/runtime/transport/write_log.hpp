#pragma once
/// @file
/// Which topics this thread has written through any WriterBase since the log was last cleared,
/// by topic id (a process-wide small integer per topic name). The executor reads it around its
/// dispatches: a reader of this process can only have become ready during a dispatch through a
/// write made by that dispatch (or by another thread, which the next waitset wait sees, read
/// conditions being level-triggered), and only a reader of a topic that was written. So the
/// executor takes only from the readers of the written topics (topic-aware draining) instead of
/// from every reader of the process, and it needs no DDS call to find them. Internal to the
/// runtime; not part of the component API.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ambidex::transport {

/// The id of a topic name, the same for every reader and writer of that name in this process
/// (interned on first use; ids are dense from 0). Thread-safe; takes a mutex, so it is meant
/// for construction time, not for the hot path.
std::uint32_t TopicId(std::string_view topic);

/// The topics written by the calling thread since its last ClearWrittenTopics() or
/// TakeWrittenTopics(), each once, in the order of their first write. When more than kMax
/// distinct topics were written, `overflow` is true and `ids` holds the first kMax.
struct WrittenTopics {
  static constexpr std::size_t kMax = 16;
  std::uint32_t ids[kMax] = {};
  std::size_t count = 0;
  bool overflow = false;
  bool empty() const noexcept { return count == 0 && !overflow; }
};

/// Records a write of topic `id` on the calling thread (WriterBase::WriteRaw calls it).
void NoteWrite(std::uint32_t id) noexcept;
/// Forgets the calling thread's writes so far.
void ClearWrittenTopics() noexcept;
/// Moves the calling thread's log into `out` (overwriting it) and clears the log.
void TakeWrittenTopics(WrittenTopics& out) noexcept;

}  // namespace ambidex::transport
