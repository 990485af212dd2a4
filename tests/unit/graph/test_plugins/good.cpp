// A well-formed test plugin: two component types with parameters and ports.
#include "framework/common/check.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/runtime/component/component.hpp"
#include "framework/runtime/plugin/register.hpp"

namespace test_plugins {

using ambidex::component::ComponentOptions;
using ambidex::component::ParamSpec;
using ambidex::component::ParamType;
using ambidex::component::Qos;

class Source final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "test::Source";
  static constexpr const char kDescription[] = "Publishes counters (test plugin).";
  explicit Source(const ComponentOptions& options) : Component(options) {
    ParamSpec rate{"rate_hz", ParamType::kDouble, 10.0, 0.1, 1000.0, "publish rate", false};
    DeclareParam(rate);
    out_ = DeclareOutputPort<ambidex_msgs_Counter>("out", "counter", Qos::Reliable(10));
  }

 private:
  ambidex::component::OutputPort<ambidex_msgs_Counter> out_;
};

class Sink final : public ambidex::component::Component {
 public:
  explicit Sink(const ComponentOptions& options) : Component(options) {
    DeclareParam<std::int64_t>("expected", 0, "messages expected");
    DeclareInputPort<ambidex_msgs_Counter>("in", "counter", Qos::Reliable(10),
                                           [](const ambidex_msgs_Counter&) {});
  }
};

// Throws ambidex::InputError (a framework exception type) from the plugin when asked to: the
// host must catch it by type across the hidden-visibility boundary (exit code 2 in `run`).
class Strict final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "test::Strict";
  explicit Strict(const ComponentOptions& options) : Component(options) {
    DeclareParam<bool>("fail", false, "throw InputError from the constructor");
    AMBIDEX_THROW_UNLESS(!GetParam<bool>("fail"), ambidex::InputError,
                         "component '{}': asked to fail", name());
  }
};

}  // namespace test_plugins

AMBIDEX_REGISTER_PLUGIN(good, test_plugins::Source, test_plugins::Sink, test_plugins::Strict);
