#include "framework/runtime/component/component.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "framework/runtime/executor/runtime.hpp"

namespace ambidex::component {

const char* ToString(State state) {
  switch (state) {
    case State::kUnconfigured:
      return "unconfigured";
    case State::kInactive:
      return "inactive";
    case State::kActive:
      return "active";
    case State::kFinalized:
      return "finalized";
    case State::kError:
      return "error";
  }
  return "?";
}

Component::Component(const ComponentOptions& options)
    : name_(options.name), options_(options), runtime_(options.runtime) {
  if (name_.empty()) throw InputError("a component needs a non-empty name");
  const auto& sinks = spdlog::default_logger()->sinks();
  logger_ = std::make_shared<spdlog::logger>(name_, sinks.begin(), sinks.end());
  logger_->set_level(spdlog::default_logger()->level());
  ParamSpec sim;
  sim.name = "use_sim_time";
  sim.type = ParamType::kBool;
  sim.default_value = false;
  sim.description = "read time from the simulation clock topic instead of the wall clock";
  sim.read_only = true;
  DeclareParam(sim);
  use_sim_time_ = GetParam<bool>("use_sim_time");
}

Component::~Component() {
  std::lock_guard lock(mutex_);
  DetachLocked();
  DestroyEntitiesLocked();
}

std::string Component::error_message() const {
  std::lock_guard lock(mutex_);
  return error_message_;
}

ComponentSchema Component::Schema() const {
  ComponentSchema schema;
  schema.type = type_name_;
  {
    std::lock_guard lock(param_mutex_);
    for (const auto& p : params_)
      schema.params.push_back(p.spec);
  }
  schema.ports = ports_;
  return schema;
}

void Component::CheckOptions() const {
  for (const auto& entry : options_.parameters) {
    const std::string& param = entry.first;
    const bool known = std::any_of(params_.begin(), params_.end(),
                                   [&](const ParamEntry& e) { return e.spec.name == param; });
    if (!known) {
      std::string declared;
      for (const auto& e : params_)
        declared += (declared.empty() ? "" : ", ") + e.spec.name;
      throw InputError(fmt::format("component '{}': unknown parameter '{}' (declared: {})", name_,
                                   param, declared));
    }
  }
  for (const auto& remap : options_.remaps) {
    const std::string& port = remap.first;
    const bool known = std::any_of(ports_.begin(), ports_.end(),
                                   [&](const PortSpec& p) { return p.name == port; });
    if (!known) {
      std::string declared;
      for (const auto& p : ports_)
        declared += (declared.empty() ? "" : ", ") + p.name;
      throw InputError(fmt::format("component '{}': remap of unknown port '{}' (ports: {})", name_,
                                   port, declared.empty() ? "none" : declared));
    }
  }
}

ParamValue Component::GetParamValue(const std::string& name) const {
  std::lock_guard lock(param_mutex_);
  for (const auto& p : params_)
    if (p.spec.name == name) return p.value;
  throw InputError(fmt::format("component '{}': unknown parameter '{}'", name_, name));
}

namespace {
// Stores an int given for a double parameter as a double.
ParamValue Normalize(const ParamSpec& spec, const ParamValue& value) {
  if (spec.type == ParamType::kDouble && TypeOf(value) == ParamType::kInt) {
    return static_cast<double>(std::get<std::int64_t>(value));
  }
  return value;
}
}  // namespace

void Component::SetParam(const std::string& name, const ParamValue& value) {
  std::lock_guard lock(param_mutex_);
  for (auto& p : params_) {
    if (p.spec.name != name) continue;
    if (p.spec.read_only) {
      throw InputError(fmt::format("component '{}': parameter '{}' is read-only", name_, name));
    }
    if (auto why = CheckValue(p.spec, value); !why.empty()) {
      throw InputError(fmt::format("component '{}': parameter '{}': {}", name_, name, why));
    }
    p.value = Normalize(p.spec, value);
    return;
  }
  throw InputError(fmt::format("component '{}': unknown parameter '{}'", name_, name));
}

void Component::DeclareParam(ParamSpec spec) {
  if (spec.name.empty()) throw Error(fmt::format("component '{}': empty parameter name", name_));
  std::lock_guard lock(param_mutex_);
  for (const auto& p : params_) {
    if (p.spec.name == spec.name) {
      throw Error(fmt::format("component '{}': parameter '{}' declared twice", name_, spec.name));
    }
  }
  if (auto why = CheckValue(spec, spec.default_value); !why.empty()) {
    throw Error(
        fmt::format("component '{}': default of parameter '{}': {}", name_, spec.name, why));
  }
  ParamValue value = Normalize(spec, spec.default_value);
  if (auto it = options_.parameters.find(spec.name); it != options_.parameters.end()) {
    if (auto why = CheckValue(spec, it->second); !why.empty()) {
      throw InputError(fmt::format("component '{}': parameter '{}': {}", name_, spec.name, why));
    }
    value = Normalize(spec, it->second);
  }
  params_.push_back({std::move(spec), std::move(value)});
}

const std::string& Component::TopicOf(const std::string& port) const {
  for (const auto& p : ports_)
    if (p.name == port) return p.topic;
  throw InputError(fmt::format("component '{}': unknown port '{}'", name_, port));
}

std::string Component::ResolveTopic(const std::string& port, const std::string& default_topic) {
  auto it = options_.remaps.find(port);
  std::string topic = it != options_.remaps.end() ? it->second : default_topic;
  if (topic.empty()) {
    throw Error(fmt::format("component '{}': port '{}' has an empty topic", name_, port));
  }
  return topic;
}

void Component::AddPort(const PortSpec& spec) {
  if (spec.name.empty()) throw Error(fmt::format("component '{}': empty port name", name_));
  for (const auto& p : ports_) {
    if (p.name == spec.name) {
      throw Error(fmt::format("component '{}': port '{}' declared twice", name_, spec.name));
    }
  }
  if (spec.qos.depth < 1) {
    throw Error(fmt::format("component '{}': port '{}': history depth {} < 1", name_, spec.name,
                            spec.qos.depth));
  }
  ports_.push_back(spec);
}

void Component::DeclarePeriodic(std::chrono::nanoseconds period, std::function<void()> callback) {
  if (period.count() <= 0) {
    throw Error(fmt::format("component '{}': periodic callback with period {} ns <= 0", name_,
                            period.count()));
  }
  periodics_.push_back({period, std::move(callback), {}});
}

std::chrono::nanoseconds Component::Now() const {
  if (runtime_ == nullptr) return clock::Clock().Now();
  return use_sim_time_ ? runtime_->sim_clock().Now() : runtime_->wall_clock().Now();
}

CallbackReturn Component::on_error(const std::string&) {
  return CallbackReturn::kFailure;
}

// ---- lifecycle ----

bool Component::RunCallback(const char* what, const std::function<CallbackReturn()>& fn) {
  CallbackReturn result;
  try {
    result = fn();
  } catch (const std::exception& e) {
    EnterErrorLocked(fmt::format("{} threw: {}", what, e.what()));
    return false;
  } catch (...) {
    EnterErrorLocked(fmt::format("{} threw a non-standard exception", what));
    return false;
  }
  if (result == CallbackReturn::kError) {
    EnterErrorLocked(fmt::format("{} returned an error", what));
    return false;
  }
  if (result == CallbackReturn::kFailure) {
    logger_->warn("{} failed; staying {}", what, ToString(state()));
    return false;
  }
  return true;
}

void Component::SetStateLocked(State state, const std::string& message) {
  state_.store(state);
  if (runtime_ != nullptr) runtime_->ReportStatus(*this, message);
}

void Component::EnterErrorLocked(const std::string& message) {
  error_message_ = message;
  DetachLocked();
  logger_->error("component '{}' entered the error state: {}", name_, message);
  SetStateLocked(State::kError, message);
  CallbackReturn recovered = CallbackReturn::kFailure;
  try {
    recovered = on_error(message);
  } catch (const std::exception& e) {
    logger_->error("on_error threw: {}", e.what());
  } catch (...) {
  }
  if (recovered == CallbackReturn::kSuccess) {
    DestroyEntitiesLocked();
    SetStateLocked(State::kUnconfigured, "recovered from: " + message);
  }
}

void Component::CreateEntitiesLocked() {
  auto& participant = runtime_->participant();
  for (auto& out : outputs_)
    out->writer = out->make(participant, out->spec.topic, out->spec.qos);
  for (auto& in : inputs_)
    in->reader = in->make(participant, in->spec.topic, in->spec.qos);
}

void Component::DestroyEntitiesLocked() {
  for (auto& in : inputs_) {
    in->condition.Reset();
    in->reader.reset();
  }
  for (auto& out : outputs_)
    out->writer.reset();
}

void Component::AttachLocked() {
  const auto now = use_sim_time_ ? runtime_->sim_clock().Now()
                                 : std::chrono::steady_clock::now().time_since_epoch();
  for (auto& p : periodics_)
    p.next = now + p.period;
  for (auto& in : inputs_)
    runtime_->Attach(*in);
  runtime_->Wake();
}

void Component::DetachLocked() {
  for (auto& in : inputs_)
    in->condition.Reset();
}

namespace {
void Require(const Component& c, State expected, const char* transition) {
  if (c.state() != expected) {
    throw LifecycleError(fmt::format("component '{}': cannot {} from state {}", c.name(),
                                     transition, ToString(c.state())));
  }
}
}  // namespace

bool Component::Configure() {
  std::lock_guard lock(mutex_);
  Require(*this, State::kUnconfigured, "configure");
  if (runtime_ == nullptr) {
    throw LifecycleError(fmt::format("component '{}': cannot configure without a runtime", name_));
  }
  if (use_sim_time_) runtime_->EnsureSimClock();
  try {
    CreateEntitiesLocked();
  } catch (const std::exception& e) {
    DestroyEntitiesLocked();
    EnterErrorLocked(fmt::format("creating ports: {}", e.what()));
    return false;
  }
  if (!RunCallback("on_configure", [this] { return on_configure(); })) {
    if (state() != State::kError) DestroyEntitiesLocked();
    return false;
  }
  SetStateLocked(State::kInactive);
  return true;
}

bool Component::Activate() {
  std::lock_guard lock(mutex_);
  Require(*this, State::kInactive, "activate");
  if (!RunCallback("on_activate", [this] { return on_activate(); })) return false;
  state_.store(State::kActive);
  AttachLocked();
  SetStateLocked(State::kActive);
  return true;
}

bool Component::Deactivate() {
  std::lock_guard lock(mutex_);
  Require(*this, State::kActive, "deactivate");
  DetachLocked();
  state_.store(State::kInactive);
  if (!RunCallback("on_deactivate", [this] { return on_deactivate(); })) {
    if (state() != State::kError) {  // stays active
      state_.store(State::kActive);
      AttachLocked();
    }
    return false;
  }
  SetStateLocked(State::kInactive);
  return true;
}

bool Component::Cleanup() {
  std::lock_guard lock(mutex_);
  if (state() == State::kError) {
    DestroyEntitiesLocked();
    error_message_.clear();
    SetStateLocked(State::kUnconfigured, "cleaned up after an error");
    return true;
  }
  Require(*this, State::kInactive, "clean up");
  if (!RunCallback("on_cleanup", [this] { return on_cleanup(); })) return false;
  DestroyEntitiesLocked();
  SetStateLocked(State::kUnconfigured);
  return true;
}

bool Component::Shutdown() {
  std::lock_guard lock(mutex_);
  if (state() == State::kFinalized) return true;
  DetachLocked();
  bool ok = true;
  if (state() != State::kError) {
    try {
      ok = on_shutdown() == CallbackReturn::kSuccess;
    } catch (const std::exception& e) {
      logger_->error("on_shutdown threw: {}", e.what());
      ok = false;
    }
  }
  DestroyEntitiesLocked();
  SetStateLocked(State::kFinalized);
  return ok;
}

void Component::Post(std::function<void()> fn) {
  if (runtime_ == nullptr) {
    throw LifecycleError(fmt::format("component '{}': Post without a runtime", name_));
  }
  runtime_->Post(*this, std::move(fn));
}

std::shared_ptr<AsyncJob> Component::RunAsync(std::function<void(const CancelToken&)> work,
                                              std::function<void(std::exception_ptr)> done) {
  if (runtime_ == nullptr) {
    throw LifecycleError(fmt::format("component '{}': RunAsync without a runtime", name_));
  }
  return runtime_->Submit(
      [this, work = std::move(work), done = std::move(done)](const CancelToken& token) {
        std::exception_ptr error;
        try {
          work(token);
        } catch (...) {
          error = std::current_exception();
        }
        if (done) {
          Post([done, error] { done(error); });
        } else if (error) {
          Post([error] { std::rethrow_exception(error); });
        }
      });
}

}  // namespace ambidex::component
