#include "framework/runtime/transport/publisher.hpp"

#include <thread>

#include <dds/dds.h>
#include <fmt/format.h>

#include "framework/runtime/transport/qos.hpp"
#include "framework/runtime/transport/write_log.hpp"

namespace ambidex::transport {

WriterBase::WriterBase(const Participant& participant, const dds_topic_descriptor* descriptor,
                       const std::string& topic, const component::Qos& qos)
    : topic_name_(topic), topic_id_(TopicId(topic)) {
  const DdsQos dds_qos = ToDdsQos(qos);  // on the writer only (see CreateTopic)
  topic_ = CreateTopic(participant, descriptor, topic);
  writer_ = Entity(
      CheckReturn(dds_create_writer(participant.handle(), topic_.get(), dds_qos.get(), nullptr),
                  fmt::format("creating a writer on '{}'", topic)));
}

void WriterBase::WriteRaw(const void* sample) {
  NoteWrite(topic_id_);  // before the write: a local reader may be ready as soon as it returns
  const dds_return_t rc = dds_write(writer_.get(), sample);
  if (rc < 0) CheckReturn(rc, fmt::format("writing to '{}'", topic_name_));
}

std::uint32_t WriterBase::matched_readers() const {
  dds_publication_matched_status_t status;
  CheckReturn(dds_get_publication_matched_status(writer_.get(), &status),
              fmt::format("matched status of '{}'", topic_name_));
  return status.current_count;
}

bool WriterBase::WaitForReaders(std::uint32_t count, std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched_readers() < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

bool WriterBase::WaitForAcks(std::chrono::nanoseconds timeout) const {
  const dds_return_t rc = dds_wait_for_acks(writer_.get(), timeout.count());
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  CheckReturn(rc, fmt::format("waiting for acknowledgements on '{}'", topic_name_));
  return true;
}

}  // namespace ambidex::transport
