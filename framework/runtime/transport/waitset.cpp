#include "framework/runtime/transport/waitset.hpp"

#include <stdexcept>

#include <dds/dds.h>

namespace ambidex::transport {

WaitSet::WaitSet(const Participant& participant) {
  waitset_ = Entity(CheckReturn(dds_create_waitset(participant.handle()), "creating a waitset"));
  guard_ = Entity(
      CheckReturn(dds_create_guardcondition(participant.handle()), "creating a guard condition"));
  CheckReturn(dds_waitset_attach(waitset_.get(), guard_.get(), 0), "attaching the guard");
}

Entity WaitSet::AttachReader(const ReaderBase& reader, std::intptr_t token) {
  if (token == 0) throw std::invalid_argument("waitset token 0 is reserved for the guard");
  Entity condition(CheckReturn(dds_create_readcondition(reader.handle(), DDS_ANY_STATE),
                               "creating a read condition on '" + reader.topic() + "'"));
  CheckReturn(dds_waitset_attach(waitset_.get(), condition.get(), token),
              "attaching a read condition on '" + reader.topic() + "'");
  return condition;
}

void WaitSet::Wake() {
  CheckReturn(dds_set_guardcondition(guard_.get(), true), "waking");
}

std::size_t WaitSet::Wait(std::chrono::nanoseconds timeout, std::span<std::intptr_t> tokens) {
  constexpr std::size_t kMax = 64;
  dds_attach_t xs[kMax];
  const dds_duration_t relative = timeout.count() < 0 ? 0 : timeout.count();
  const dds_return_t n = dds_waitset_wait(waitset_.get(), xs, kMax, relative);
  CheckReturn(n, "waiting on the waitset");
  std::size_t out = 0;
  const std::size_t count = static_cast<std::size_t>(n) < kMax ? static_cast<std::size_t>(n) : kMax;
  for (std::size_t i = 0; i < count; ++i) {
    if (xs[i] == 0) {
      bool triggered = false;
      (void)dds_take_guardcondition(guard_.get(), &triggered);
    } else if (out < tokens.size()) {
      tokens[out++] = static_cast<std::intptr_t>(xs[i]);
    }
  }
  return out;
}

}  // namespace ambidex::transport
