// The fault-injection plugin: proxies that make a graph's streams lossy for fault tests.
#include "framework/runtime/plugin/register.hpp"
#include "plugins/faults/lossy_joint_states.hpp"

AMBIDEX_REGISTER_PLUGIN(faults, faults::LossyJointStates);
