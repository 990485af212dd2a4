// The example plugin's entry point: the one registration line
// (framework/runtime/plugin/register.hpp).
#include "framework/runtime/plugin/register.hpp"
#include "plugins/example/listener.hpp"
#include "plugins/example/talker.hpp"

AMBIDEX_REGISTER_PLUGIN(example, example::Talker, example::Listener);
