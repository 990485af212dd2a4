#pragma once
// A configurable test component: counts lifecycle calls, returns scripted results, and
// optionally throws from its callbacks.
#include <atomic>
#include <functional>
#include <string>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/component/component.hpp"

namespace ambidex::test {

using component::CallbackReturn;

class Probe : public component::Component {
 public:
  explicit Probe(const component::ComponentOptions& options) : Component(options) {}

  CallbackReturn configure_result = CallbackReturn::kSuccess;
  CallbackReturn activate_result = CallbackReturn::kSuccess;
  CallbackReturn deactivate_result = CallbackReturn::kSuccess;
  CallbackReturn cleanup_result = CallbackReturn::kSuccess;
  CallbackReturn error_result = CallbackReturn::kFailure;
  bool throw_in_activate = false;
  std::atomic<int> configured{0}, activated{0}, deactivated{0}, cleaned{0}, shut{0}, errors{0};
  std::string last_error;

  // Expose the protected declarations to tests.
  using Component::DeclareInputPort;
  using Component::DeclareOutputPort;
  using Component::DeclareParam;
  using Component::DeclarePeriodic;

 protected:
  CallbackReturn on_configure() override {
    ++configured;
    return configure_result;
  }
  CallbackReturn on_activate() override {
    ++activated;
    if (throw_in_activate) throw std::runtime_error("boom in activate");
    return activate_result;
  }
  CallbackReturn on_deactivate() override {
    ++deactivated;
    return deactivate_result;
  }
  CallbackReturn on_cleanup() override {
    ++cleaned;
    return cleanup_result;
  }
  CallbackReturn on_shutdown() override {
    ++shut;
    return CallbackReturn::kSuccess;
  }
  CallbackReturn on_error(const std::string& message) override {
    ++errors;
    last_error = message;
    return error_result;
  }
};

inline component::ComponentOptions Options(const std::string& name,
                                           component::Runtime* runtime = nullptr) {
  component::ComponentOptions o;
  o.name = name;
  o.runtime = runtime;
  return o;
}

}  // namespace ambidex::test
