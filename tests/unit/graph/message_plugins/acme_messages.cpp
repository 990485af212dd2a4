// A plugin whose only content is its own message type: acme::msgs::Report (acme_msgs.idl).
#include "framework/runtime/plugin/register.hpp"
#include "framework/runtime/plugin/register_messages.hpp"
#include "tests/unit/graph/message_plugins/acme_msgs.hpp"

AMBIDEX_REGISTER_PLUGIN(acme_messages);
AMBIDEX_REGISTER_MESSAGES(acme_msgs_Report);
