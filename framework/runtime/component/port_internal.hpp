#pragma once
/// @file
/// The runtime side of declared ports and timers (not part of the component API): what a
/// component keeps per port between its constructor (declaration) and configure (DDS entities).
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "framework/runtime/component/port_spec.hpp"
#include "framework/runtime/transport/entity.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::component {
class Component;
}

namespace ambidex::component::internal {

struct OutputSlot {
  PortSpec spec;  ///< topic is the resolved (remapped) topic
  std::function<std::unique_ptr<transport::WriterBase>(const transport::Participant&,
                                                       const std::string&, const Qos&)>
      make;
  std::unique_ptr<transport::WriterBase> writer;  ///< exists from configure to cleanup
};

struct InputSlot {
  PortSpec spec;
  Component* owner = nullptr;
  std::function<std::unique_ptr<transport::ReaderBase>(const transport::Participant&,
                                                       const std::string&, const Qos&)>
      make;
  /// Takes the pending samples of `reader` and calls the component's callback for each.
  std::function<int(transport::ReaderBase&)> dispatch;
  std::unique_ptr<transport::ReaderBase> reader;  ///< exists from configure to cleanup
  transport::Entity condition;                    ///< attached to the waitset while active
};

struct PeriodicSlot {
  std::chrono::nanoseconds period{0};
  std::function<void()> callback;
  std::chrono::nanoseconds next{0};  ///< steady-clock (wall) or simulation time of the next call
};

}  // namespace ambidex::component::internal
