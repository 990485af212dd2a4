// A plugin that registers a message type of the framework as its own: refused at load time.
#include "framework/msgs/messages.hpp"
#include "framework/runtime/plugin/register.hpp"
#include "framework/runtime/plugin/register_messages.hpp"

AMBIDEX_REGISTER_PLUGIN(message_clash);
AMBIDEX_REGISTER_MESSAGES(ambidex_msgs_Counter);
