#pragma once
/// @file
/// The layout fingerprint of the component plugin ABI: a compile-time hash (layout_fingerprint.hpp)
/// of the size and alignment of every type whose layout a plugin compiles into its code through
/// register.hpp and the component headers, of the offsets of the descriptor fields, and of the
/// compiler / standard-library ABI macros. AMBIDEX_REGISTER_PLUGIN stores the plugin's value in
/// ambidex_plugin_descriptor::layout_fingerprint; PluginLibrary::Open compares it with the
/// framework's, so a layout change without a kAbiVersion bump is still caught.
///
/// Add a type here when a plugin starts to see its layout (an inline member function, a template
/// instantiated in the plugin, a by-value member of a boundary type, an exception the host
/// catches). The planner types have their own list (plugins/planners/planner.hpp).
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/runtime/component/component.hpp"
#include "framework/runtime/component/component_options.hpp"
#include "framework/runtime/component/component_schema.hpp"
#include "framework/runtime/component/parameter.hpp"
#include "framework/runtime/component/port_internal.hpp"
#include "framework/runtime/component/port_spec.hpp"
#include "framework/runtime/executor/async_job.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/plugin/layout_fingerprint.hpp"
#include "framework/runtime/plugin/plugin_abi.hpp"
#include "framework/runtime/transport/entity.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::plugin {

static_assert(std::is_standard_layout_v<ambidex_plugin_descriptor> &&
              std::is_standard_layout_v<ambidex_component_type>);
static_assert(offsetof(ambidex_plugin_descriptor, abi_version) == 0 &&
                  offsetof(ambidex_plugin_descriptor, layout_fingerprint) == 8,
              "the loader reads abi_version and layout_fingerprint before anything else");

/// Every layout the component side of a plugin depends on, in a fixed order.
inline constexpr LayoutItem kComponentLayout[] = {
    // The descriptor and its type table (read by the loader).
    SizeAlign<ambidex_plugin_descriptor>(),
    AMBIDEX_LAYOUT_MEMBER(ambidex_plugin_descriptor, abi_version),
    AMBIDEX_LAYOUT_MEMBER(ambidex_plugin_descriptor, layout_fingerprint),
    AMBIDEX_LAYOUT_MEMBER(ambidex_plugin_descriptor, name),
    AMBIDEX_LAYOUT_MEMBER(ambidex_plugin_descriptor, num_types),
    AMBIDEX_LAYOUT_MEMBER(ambidex_plugin_descriptor, types),
    SizeAlign<ambidex_component_type>(),
    AMBIDEX_LAYOUT_MEMBER(ambidex_component_type, type),
    AMBIDEX_LAYOUT_MEMBER(ambidex_component_type, description),
    AMBIDEX_LAYOUT_MEMBER(ambidex_component_type, factory),
    SizeAlign<ComponentFactory>(),
    // The component base and what a plugin's constructor fills in (templates of component.hpp
    // touch its private members: DeclareOutputPort, DeclareInputPort, GetParam).
    SizeAlign<component::Component>(),
    SizeAlign<component::ComponentOptions>(),
    SizeAlign<component::ComponentSchema>(),
    SizeAlign<component::State>(),
    SizeAlign<component::CallbackReturn>(),
    // Parameters.
    SizeAlign<component::ParamValue>(),
    SizeAlign<component::ParamType>(),
    SizeAlign<component::ParamSpec>(),
    // Ports: the specs, the slots a component keeps, the handles and the DDS readers / writers
    // (Publisher<T> / Subscriber<T> are instantiated in the plugin on top of these bases).
    SizeAlign<component::Qos>(),
    SizeAlign<component::PortSpec>(),
    SizeAlign<component::PortDirection>(),
    SizeAlign<component::internal::OutputSlot>(),
    SizeAlign<component::internal::InputSlot>(),
    SizeAlign<component::internal::PeriodicSlot>(),
    SizeAlign<component::OutputPort<ambidex_msgs_Counter>>(),
    SizeAlign<transport::WriterBase>(),
    SizeAlign<transport::ReaderBase>(),
    SizeAlign<transport::Publisher<ambidex_msgs_Counter>>(),
    SizeAlign<transport::Subscriber<ambidex_msgs_Counter>>(),
    SizeAlign<transport::Entity>(),
    SizeAlign<transport::Participant>(),
    // The runtime a component reaches through runtime() and RunAsync.
    SizeAlign<component::Runtime>(),
    SizeAlign<component::RuntimeOptions>(),
    SizeAlign<component::AsyncJob>(),
    SizeAlign<component::CancelToken>(),
    // Exceptions thrown in a plugin and caught by type in the host.
    SizeAlign<Error>(),
    SizeAlign<InputError>(),
    SizeAlign<TransportError>(),
    SizeAlign<component::LifecycleError>(),
    // The messages a plugin's ports carry (generated C structs).
    SizeAlign<ambidex_msgs_Time>(),
    SizeAlign<ambidex_msgs_Header>(),
    SizeAlign<ambidex_msgs_Pose>(),
    SizeAlign<ambidex_msgs_Clock>(),
    SizeAlign<ambidex_msgs_ComponentStatus>(),
    SizeAlign<ambidex_msgs_Counter>(),
    SizeAlign<ambidex_msgs_Float64>(),
    SizeAlign<ambidex_msgs_Float64Array>(),
    SizeAlign<ambidex_msgs_Text>(),
    SizeAlign<ambidex_msgs_PoseStamped>(),
    SizeAlign<ambidex_msgs_JointState>(),
    SizeAlign<ambidex_msgs_JointVelocityCommand>(),
    SizeAlign<ambidex_msgs_JointTrajectory>(),
    SizeAlign<ambidex_msgs_Shape>(),
    SizeAlign<ambidex_msgs_ObjectPose>(),
    SizeAlign<ambidex_msgs_ObjectList>(),
    SizeAlign<ambidex_msgs_Grasp>(),
    SizeAlign<ambidex_msgs_EefGrasps>(),
    SizeAlign<ambidex_msgs_Scene>(),
    SizeAlign<ambidex_msgs_HandMarkerObservation>(),
    SizeAlign<ambidex_msgs_Wrench>(),
    SizeAlign<ambidex_msgs_PlanRequest>(),
    SizeAlign<ambidex_msgs_PlanTimings>(),
    SizeAlign<ambidex_msgs_PlanResult>(),
    SizeAlign<ambidex_msgs_PlanCancel>(),
    SizeAlign<ambidex_msgs_ExecuteRequest>(),
    SizeAlign<ambidex_msgs_ExecuteCancel>(),
    SizeAlign<ambidex_msgs_ExecutionStatus>(),
    SizeAlign<ambidex_msgs_ComplianceCommand>(),
    SizeAlign<ambidex_msgs_HandCommand>(),
    SizeAlign<ambidex_msgs_HandState>(),
    // The standard-library types inside the above (a libstdc++ change shows here first).
    SizeAlign<std::string>(),
    SizeAlign<std::vector<double>>(),
    SizeAlign<std::vector<std::string>>(),
    SizeAlign<std::map<std::string, std::string>>(),
    SizeAlign<std::optional<double>>(),
    SizeAlign<std::function<void()>>(),
    SizeAlign<std::shared_ptr<int>>(),
    SizeAlign<std::unique_ptr<int>>(),
    SizeAlign<std::exception_ptr>(),
    SizeAlign<std::runtime_error>(),
    SizeAlign<std::mutex>(),
    SizeAlign<std::recursive_mutex>(),
    SizeAlign<std::chrono::nanoseconds>(),
};

/// The fingerprint of kComponentLayout and the toolchain (kToolchainLayout): what
/// ambidex_plugin_descriptor::layout_fingerprint must equal.
inline constexpr std::uint64_t kLayoutFingerprint = FingerprintWithToolchain(kComponentLayout);

}  // namespace ambidex::plugin
