#pragma once
/// @file
/// The QoS of the example's "counter" topic, public so that a component talking to the Talker or
/// the Listener uses the same: reliable and transient-local with a history of 1000, so that a
/// reader that matches after the first messages (discovery takes a few ms between processes)
/// still receives them from the writer's history.
#include "framework/runtime/component/port_spec.hpp"

namespace example {

inline const ambidex::component::Qos kCounterQos{ambidex::component::Reliability::kReliable,
                                                 ambidex::component::Durability::kTransientLocal,
                                                 1000};

}  // namespace example
