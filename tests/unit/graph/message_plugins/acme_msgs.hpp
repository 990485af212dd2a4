#pragma once
/// @file
/// The C++ side of acme_msgs.idl: the field tables of its types, for the plugin and its tests.
#include "acme_msgs.h"
#include "framework/msgs/messages.hpp"

AMBIDEX_MESSAGE_ENUM(acme_msgs_Mode, acme_msgs, MODE_OFF, MODE_ON, MODE_AUTO);
AMBIDEX_MESSAGE_FIELDS(acme_msgs_Reading, "acme::msgs::Reading", tag, level, ratio, flags, mode);
AMBIDEX_MESSAGE_TYPE(acme_msgs_Report, "acme::msgs::Report", header, pose, readings, modes, notes,
                     ok, small, usmall, letter, big);
