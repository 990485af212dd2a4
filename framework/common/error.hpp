#pragma once
/// @file
/// The one base of every domain failure in Ambidex, and the families below it. Callers that only
/// want "it failed, say why" catch ambidex::Error; tools map InputError to exit code 2.
#include <stdexcept>
#include <string>

namespace ambidex {

/// Base of all Ambidex exceptions.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input from a user: a file that does not parse, a value out of range, an unknown name.
/// Messages name the file (with line:col where known) or the field.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A failure of the transport layer (Cyclone DDS), with the dds_strretcode() text.
class TransportError : public Error {
 public:
  using Error::Error;
};

}  // namespace ambidex
