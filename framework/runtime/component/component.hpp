#pragma once
/// @file
/// The base class of every Ambidex component (after rclcpp_lifecycle and Drake's LeafSystem).
/// A component declares its parameters, ports and periodic callbacks in its constructor; the
/// constructor never touches DDS, so the plugin loader can construct one with
/// `options.runtime == nullptr` to read its Schema(). The Runtime then drives the lifecycle
///
///   unconfigured --Configure--> inactive --Activate--> active --Deactivate--> inactive
///   inactive --Cleanup--> unconfigured;   any --Shutdown--> finalized
///
/// and enters the error state when a callback returns kError or throws (lifecycle, message,
/// periodic or posted callbacks alike): the component's name and the message are logged and
/// published as a ComponentStatus, its callbacks stop, and the other components keep running.
/// Callbacks of one component never run concurrently.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/runtime/component/component_options.hpp"
#include "framework/runtime/component/component_schema.hpp"
#include "framework/runtime/component/port_internal.hpp"

namespace spdlog {
class logger;
}

namespace ambidex::component {

class AsyncJob;
class CancelToken;

enum class State { kUnconfigured, kInactive, kActive, kFinalized, kError };
/// "unconfigured", "inactive", "active", "finalized", "error".
const char* ToString(State state);

/// What a lifecycle callback returns: success, failure (stay in the current state) or error
/// (enter the error state).
enum class CallbackReturn { kSuccess, kFailure, kError };

/// A transition that is not allowed from the current state (e.g. Activate() when unconfigured).
class LifecycleError : public Error {
 public:
  using Error::Error;
};

/// A handle to a declared output port; cheap to copy, valid as long as its component.
template <transport::Message T>
class OutputPort {
 public:
  OutputPort() = default;
  /// Publishes `message` if the component is configured (the writer exists from configure to
  /// cleanup); returns false (and drops the message) otherwise. Call it from the component's
  /// own callbacks. @throws TransportError on a DDS failure.
  bool Publish(const T& message) const {
    if (slot_ == nullptr || !slot_->writer) return false;
    static_cast<transport::Publisher<T>*>(slot_->writer.get())->Publish(message);
    return true;
  }
  /// Readers matched to this port now (0 while unconfigured).
  std::uint32_t matched_readers() const {
    return slot_ && slot_->writer ? slot_->writer->matched_readers() : 0;
  }
  /// Waits until `count` readers are matched; false on timeout or while unconfigured.
  bool WaitForReaders(std::uint32_t count, std::chrono::nanoseconds timeout) const {
    return slot_ && slot_->writer && slot_->writer->WaitForReaders(count, timeout);
  }
  /// The resolved topic ("" for a default-constructed handle).
  const std::string& topic() const {
    static const std::string kNone;
    return slot_ ? slot_->spec.topic : kNone;
  }

 private:
  friend class Component;
  explicit OutputPort(internal::OutputSlot* slot) : slot_(slot) {}
  internal::OutputSlot* slot_ = nullptr;
};

class Component {
 public:
  /// Declares the parameter use_sim_time (bool, read-only, default false).
  /// @throws InputError when options.name is empty or use_sim_time has a bad value.
  explicit Component(const ComponentOptions& options);
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }
  /// The registered type ("example::Talker"); set by the factory (plugin registration).
  const std::string& type_name() const { return type_name_; }
  void set_type_name(std::string type_name) { type_name_ = std::move(type_name); }
  State state() const { return state_.load(); }
  /// The message that put the component into the error state ("" otherwise).
  std::string error_message() const;
  Runtime* runtime() const { return runtime_; }

  /// The declared parameters (with their defaults) and ports (with their default topics).
  ComponentSchema Schema() const;
  /// Checks the options against the declarations: every parameter set and every port remapped
  /// must have been declared. The Runtime calls it in AddComponent.
  /// @throws InputError naming the component and the unknown parameter or port.
  void CheckOptions() const;

  /// The current value of a parameter. @throws InputError for an unknown name; Error when T
  /// does not match the declared type (int is readable as double; any integral type as int).
  template <class T>
  T GetParam(const std::string& name) const;
  ParamValue GetParamValue(const std::string& name) const;
  /// Changes a parameter at run time. @throws InputError if unknown, read-only, of the wrong
  /// type or out of range.
  void SetParam(const std::string& name, const ParamValue& value);
  /// The topic of a port after remapping. @throws InputError for an unknown port.
  const std::string& TopicOf(const std::string& port) const;

  /// Lifecycle transitions, normally driven by the Runtime; each returns whether it happened
  /// (false when the callback returned kFailure or the component entered the error state).
  /// @throws LifecycleError when the transition is not allowed from the current state, or when
  /// the component has no runtime (Configure).
  bool Configure();
  bool Activate();
  bool Deactivate();
  /// From inactive (or error, to recover) back to unconfigured; deletes the DDS entities.
  bool Cleanup();
  /// From any state to finalized; a no-op when finalized.
  bool Shutdown();

  /// Now on the component's clock: wall time, or simulation time when use_sim_time is true.
  std::chrono::nanoseconds Now() const;
  bool uses_sim_time() const { return use_sim_time_; }
  /// This component's logger (its name is the logger name).
  spdlog::logger& logger() const { return *logger_; }

  /// Runs `fn` on the executor thread, serialized with this component's callbacks, if the
  /// component is then inactive or active. Thread-safe (e.g. from a worker task).
  void Post(std::function<void()> fn);
  /// Runs `work` in the runtime's TBB arena (for long computations such as planning). `work`
  /// should poll token.cancelled() (or pass token.context() to TBB algorithms). `done` is
  /// posted back (see Post) when it ends; an exception from `work` reaches `done` as a
  /// non-null exception_ptr (or, without `done`, puts the component into the error state).
  /// @pre configured (runtime != nullptr).
  std::shared_ptr<AsyncJob> RunAsync(std::function<void(const CancelToken&)> work,
                                     std::function<void(std::exception_ptr)> done = {});

 protected:
  virtual CallbackReturn on_configure() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn on_activate() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn on_deactivate() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn on_cleanup() { return CallbackReturn::kSuccess; }
  virtual CallbackReturn on_shutdown() { return CallbackReturn::kSuccess; }
  /// Called when the error state is entered. kSuccess recovers to unconfigured (DDS entities
  /// deleted); anything else stays in the error state.
  virtual CallbackReturn on_error(const std::string& message);

  /// Declares a parameter; its value is the options' value if given, else the default.
  /// @throws Error for an empty or duplicate name or a default that fails its own spec;
  /// InputError naming component and parameter when the options' value fails CheckValue.
  void DeclareParam(ParamSpec spec);
  /// Typed shorthand without a range.
  template <class T>
  void DeclareParam(std::string name, T default_value, std::string description,
                    bool read_only = false);

  /// Declares an output port of message type T; topic = the options' remap or default_topic.
  /// @throws Error for an empty or duplicate port name or an empty topic.
  template <transport::Message T>
  OutputPort<T> DeclareOutputPort(const std::string& name, const std::string& default_topic,
                                  Qos qos = {});
  /// Declares an input port; `callback` runs on the executor for each message while active.
  template <transport::Message T>
  void DeclareInputPort(const std::string& name, const std::string& default_topic, Qos qos,
                        std::function<void(const T&)> callback);
  /// Declares a callback that runs every `period` (of the component's clock) while active.
  /// @throws Error when period <= 0.
  void DeclarePeriodic(std::chrono::nanoseconds period, std::function<void()> callback);

 private:
  friend class Runtime;
  struct ParamEntry {
    ParamSpec spec;
    ParamValue value;
  };
  std::string ResolveTopic(const std::string& port, const std::string& default_topic);
  void AddPort(const PortSpec& spec);
  // Transition bodies; the caller holds mutex_.
  bool RunCallback(const char* what, const std::function<CallbackReturn()>& fn);
  void EnterErrorLocked(const std::string& message);
  void CreateEntitiesLocked();
  void DestroyEntitiesLocked();
  void AttachLocked();
  void DetachLocked();
  void SetStateLocked(State state, const std::string& message = "");

  std::string name_;
  std::string type_name_;
  ComponentOptions options_;
  Runtime* runtime_ = nullptr;
  bool use_sim_time_ = false;
  std::shared_ptr<spdlog::logger> logger_;
  std::atomic<State> state_{State::kUnconfigured};
  mutable std::recursive_mutex mutex_;  // serializes callbacks and transitions
  mutable std::mutex param_mutex_;
  std::string error_message_;
  std::vector<ParamEntry> params_;
  std::vector<PortSpec> ports_;
  std::vector<std::unique_ptr<internal::OutputSlot>> outputs_;
  std::vector<std::unique_ptr<internal::InputSlot>> inputs_;
  std::vector<internal::PeriodicSlot> periodics_;
};

// ---- templates ----

template <class T>
T Component::GetParam(const std::string& name) const {
  const ParamValue value = GetParamValue(name);
  if constexpr (std::is_same_v<T, bool>) {
    if (const auto* b = std::get_if<bool>(&value)) return *b;
  } else if constexpr (std::is_floating_point_v<T>) {
    if (const auto* d = std::get_if<double>(&value)) return static_cast<T>(*d);
    if (const auto* i = std::get_if<std::int64_t>(&value)) return static_cast<T>(*i);
  } else if constexpr (std::is_integral_v<T>) {
    if (const auto* i = std::get_if<std::int64_t>(&value)) return static_cast<T>(*i);
  } else {
    if (const auto* v = std::get_if<T>(&value)) return *v;
  }
  throw Error("component '" + name_ + "': parameter '" + name + "' is " + ToString(TypeOf(value)) +
              ", read with another type");
}

template <class T>
void Component::DeclareParam(std::string name, T default_value, std::string description,
                             bool read_only) {
  ParamSpec spec;
  spec.name = std::move(name);
  if constexpr (std::is_same_v<T, bool>) {
    spec.default_value = default_value;
  } else if constexpr (std::is_floating_point_v<T>) {
    spec.default_value = static_cast<double>(default_value);
  } else if constexpr (std::is_integral_v<T>) {
    spec.default_value = static_cast<std::int64_t>(default_value);
  } else if constexpr (std::is_convertible_v<T, std::string>) {
    spec.default_value = std::string(default_value);
  } else {
    spec.default_value = std::move(default_value);
  }
  spec.type = TypeOf(spec.default_value);
  spec.description = std::move(description);
  spec.read_only = read_only;
  DeclareParam(std::move(spec));
}

template <transport::Message T>
OutputPort<T> Component::DeclareOutputPort(const std::string& name,
                                           const std::string& default_topic, Qos qos) {
  auto slot = std::make_unique<internal::OutputSlot>();
  slot->spec = {name, PortDirection::kOutput, transport::MessageTraits<T>::kTypeName,
                ResolveTopic(name, default_topic), qos};
  AddPort(slot->spec);
  slot->make = [](const transport::Participant& p, const std::string& topic, const Qos& q) {
    return std::unique_ptr<transport::WriterBase>(new transport::Publisher<T>(p, topic, q));
  };
  outputs_.push_back(std::move(slot));
  return OutputPort<T>(outputs_.back().get());
}

template <transport::Message T>
void Component::DeclareInputPort(const std::string& name, const std::string& default_topic, Qos qos,
                                 std::function<void(const T&)> callback) {
  auto slot = std::make_unique<internal::InputSlot>();
  slot->spec = {name, PortDirection::kInput, transport::MessageTraits<T>::kTypeName,
                ResolveTopic(name, default_topic), qos};
  AddPort(slot->spec);
  slot->owner = this;
  slot->make = [](const transport::Participant& p, const std::string& topic, const Qos& q) {
    return std::unique_ptr<transport::ReaderBase>(new transport::Subscriber<T>(p, topic, q));
  };
  slot->dispatch = [cb = std::move(callback)](transport::ReaderBase& reader) {
    return static_cast<transport::Subscriber<T>&>(reader).Take(cb);
  };
  inputs_.push_back(std::move(slot));
}

}  // namespace ambidex::component
