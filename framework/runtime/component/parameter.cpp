#include "framework/runtime/component/parameter.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace ambidex::component {

const char* ToString(ParamType type) {
  switch (type) {
    case ParamType::kBool:
      return "bool";
    case ParamType::kInt:
      return "int";
    case ParamType::kDouble:
      return "double";
    case ParamType::kString:
      return "string";
    case ParamType::kDoubleList:
      return "double[]";
    case ParamType::kStringList:
      return "string[]";
  }
  return "?";
}

ParamType TypeOf(const ParamValue& value) {
  return static_cast<ParamType>(value.index());
}

std::string ToString(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return fmt::format("{}", i); }
    std::string operator()(double d) const { return fmt::format("{}", d); }
    std::string operator()(const std::string& s) const { return fmt::format("\"{}\"", s); }
    std::string operator()(const std::vector<double>& v) const {
      return fmt::format("[{}]", fmt::join(v, ", "));
    }
    std::string operator()(const std::vector<std::string>& v) const {
      return fmt::format("[{}]", fmt::join(v, ", "));
    }
  };
  return std::visit(Visitor{}, value);
}

namespace {
std::string CheckRange(const ParamSpec& spec, double v) {
  const bool below = spec.min && (spec.min_exclusive ? v <= *spec.min : v < *spec.min);
  const bool above = spec.max && (spec.max_exclusive ? v >= *spec.max : v > *spec.max);
  if (below || above) {
    return fmt::format("{} is outside {}{}, {}{}", v, spec.min && spec.min_exclusive ? "(" : "[",
                       spec.min ? fmt::format("{}", *spec.min) : "-inf",
                       spec.max ? fmt::format("{}", *spec.max) : "inf",
                       spec.max && spec.max_exclusive ? ")" : "]");
  }
  return "";
}

bool IsEmpty(const ParamValue& value) {
  return std::visit(
      [](const auto& v) {
        if constexpr (requires { v.empty(); }) {
          return v.empty();
        } else {
          return false;
        }
      },
      value);
}
}  // namespace

std::string CheckGraphValue(const ParamSpec& spec, const ParamValue& value) {
  if (spec.required && IsEmpty(value)) {
    return fmt::format("is required and must not be empty ({})", spec.description);
  }
  return CheckValue(spec, value);
}

std::string CheckValue(const ParamSpec& spec, const ParamValue& value) {
  const ParamType got = TypeOf(value);
  if (spec.type == ParamType::kDouble && got == ParamType::kInt) {
    return CheckRange(spec, static_cast<double>(std::get<std::int64_t>(value)));
  }
  if (got != spec.type) {
    return fmt::format("expected {}, got {}", ToString(spec.type), ToString(got));
  }
  switch (got) {
    case ParamType::kInt:
      return CheckRange(spec, static_cast<double>(std::get<std::int64_t>(value)));
    case ParamType::kDouble:
      return CheckRange(spec, std::get<double>(value));
    case ParamType::kDoubleList:
      for (double v : std::get<std::vector<double>>(value)) {
        if (auto why = CheckRange(spec, v); !why.empty()) return why;
      }
      return "";
    default:
      return "";
  }
}

}  // namespace ambidex::component
