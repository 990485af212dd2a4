#include "framework/runtime/transport/write_log.hpp"

#include <mutex>
#include <string>
#include <unordered_map>

namespace ambidex::transport {

namespace {
thread_local WrittenTopics t_log;

struct TopicRegistry {
  std::mutex mutex;
  std::unordered_map<std::string, std::uint32_t> ids;
};
TopicRegistry& Registry() {
  static TopicRegistry registry;  // used by constructors only, never by a destructor
  return registry;
}
}  // namespace

std::uint32_t TopicId(std::string_view topic) {
  TopicRegistry& r = Registry();
  std::lock_guard lock(r.mutex);
  const auto [it, inserted] =
      r.ids.try_emplace(std::string(topic), static_cast<std::uint32_t>(r.ids.size()));
  return it->second;
}

void NoteWrite(std::uint32_t id) noexcept {
  WrittenTopics& log = t_log;
  for (std::size_t i = 0; i < log.count; ++i)
    if (log.ids[i] == id) return;
  if (log.count < WrittenTopics::kMax) {
    log.ids[log.count++] = id;
  } else {
    log.overflow = true;
  }
}

void ClearWrittenTopics() noexcept {
  t_log.count = 0;
  t_log.overflow = false;
}

void TakeWrittenTopics(WrittenTopics& out) noexcept {
  WrittenTopics& log = t_log;
  out.count = log.count;
  out.overflow = log.overflow;
  for (std::size_t i = 0; i < log.count; ++i)
    out.ids[i] = log.ids[i];
  log.count = 0;
  log.overflow = false;
}

}  // namespace ambidex::transport
