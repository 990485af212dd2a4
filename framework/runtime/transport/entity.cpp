#include "framework/runtime/transport/entity.hpp"

#include <dds/dds.h>
#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::transport {

std::int32_t CheckReturn(std::int32_t rc, std::string_view what) {
  if (rc < 0) throw TransportError(fmt::format("{}: {}", what, dds_strretcode(rc)));
  return rc;
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    Reset();
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

void Entity::Reset() {
  if (handle_ > 0) {
    // A child may already be gone with its parent (DDS_RETCODE_BAD_PARAMETER): nothing to do.
    (void)dds_delete(handle_);
  }
  handle_ = 0;
}

}  // namespace ambidex::transport
