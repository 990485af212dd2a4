#include "framework/runtime/graph/graph_loader.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "framework/runtime/graph/loader_internal.hpp"

namespace ambidex::graph {
namespace internal {

std::map<std::string, std::string> ResolveArguments(std::vector<ArgumentDecl>& decls,
                                                    const Overrides& overrides,
                                                    const std::string& file, const Context& ctx) {
  std::map<std::string, std::string> values;
  for (auto& decl : decls) {
    if (const auto it = overrides.values.find(decl.name); it != overrides.values.end()) {
      decl.value = it->second;
    } else if (decl.has_default) {
      decl.value = decl.default_value;
    } else {
      ctx.Error(decl.location,
                fmt::format("argument '{}' has no default and no value was given (--arg {}=VALUE)",
                            decl.name, decl.name));
      values[decl.name] = std::string(kUnsetArgument);
      continue;
    }
    values[decl.name] = decl.value;
  }
  for (const auto& override_value : overrides.values) {
    const std::string& name = override_value.first;
    const bool declared = std::any_of(decls.begin(), decls.end(),
                                      [&](const ArgumentDecl& d) { return d.name == name; });
    if (declared) continue;
    std::string known;
    for (const auto& d : decls)
      known += (known.empty() ? "" : ", ") + d.name;
    if (const auto it = overrides.locations.find(name); it != overrides.locations.end()) {
      ctx.Error(it->second, fmt::format("argument '{}' is not declared by {} (declared: {})", name,
                                        file, known.empty() ? "none" : known));
    } else {
      ctx.Error(SourceLocation{file, 1, 1},
                fmt::format("argument '{}' given on the command line is not declared "
                            "(declared: {})",
                            name, known.empty() ? "none" : known));
    }
  }
  return values;
}

std::optional<std::string> Substitute(std::string_view text,
                                      const std::map<std::string, std::string>& args,
                                      const SourceLocation& at, const Context& ctx) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t start = text.find("$(", pos);
    if (start == std::string_view::npos) {
      out.append(text.substr(pos));
      return out;
    }
    out.append(text.substr(pos, start - pos));
    const std::size_t end = text.find(')', start);
    if (end == std::string_view::npos) {
      ctx.Error(at, fmt::format("unterminated '$(' in '{}'", text));
      return std::nullopt;
    }
    std::string_view inner = text.substr(start + 2, end - start - 2);
    while (!inner.empty() && inner.front() == ' ')
      inner.remove_prefix(1);
    while (!inner.empty() && inner.back() == ' ')
      inner.remove_suffix(1);
    if (inner.starts_with("env ") || inner == "env") {
      // $(env NAME) or $(env NAME DEFAULT): the process environment at load time (as ROS 2
      // launch). The default is the rest of the text, trimmed; an unset variable without a
      // default is an error (a set but empty variable is the empty string).
      std::string_view rest = inner.substr(3);
      while (!rest.empty() && rest.front() == ' ')
        rest.remove_prefix(1);
      const std::size_t space = rest.find(' ');
      const std::string name(rest.substr(0, space));
      std::optional<std::string_view> fallback;
      if (space != std::string_view::npos) {
        std::string_view d = rest.substr(space + 1);
        while (!d.empty() && d.front() == ' ')
          d.remove_prefix(1);
        fallback = d;
      }
      if (name.empty()) {
        ctx.Error(at, fmt::format("'$({})' in '{}' names no environment variable: use "
                                  "$(env NAME) or $(env NAME DEFAULT)",
                                  inner, text));
        return std::nullopt;
      }
      if (const char* value = std::getenv(name.c_str())) {
        out.append(value);
      } else if (fallback) {
        out.append(*fallback);
      } else {
        ctx.Error(at, fmt::format("environment variable '{}' is not set (in '{}'; give a "
                                  "default with $(env {} DEFAULT))",
                                  name, text, name));
        return std::nullopt;
      }
      pos = end + 1;
      continue;
    }
    if (!inner.starts_with("arg ")) {
      ctx.Error(at, fmt::format("unknown substitution '$({})': only $(arg NAME), $(env NAME) and "
                                "$(env NAME DEFAULT) are supported",
                                inner));
      return std::nullopt;
    }
    std::string_view name = inner.substr(4);
    while (!name.empty() && name.front() == ' ')
      name.remove_prefix(1);
    const auto it = args.find(std::string(name));
    if (it == args.end()) {
      std::string known;
      for (const auto& [k, v] : args)
        known += (known.empty() ? "" : ", ") + k;
      ctx.Error(at, fmt::format("unknown argument '{}' in '{}' (declared: {})", name, text,
                                known.empty() ? "none" : known));
      return std::nullopt;
    }
    if (it->second == kUnsetArgument) return std::nullopt;  // reported where it is declared
    out.append(it->second);
    pos = end + 1;
  }
}

namespace {

bool IsBoolText(std::string_view s, bool& value) {
  if (s == "true" || s == "True" || s == "TRUE") return value = true, true;
  if (s == "false" || s == "False" || s == "FALSE") return value = false, true;
  return false;
}

bool IsIntText(std::string_view s, std::int64_t& value) {
  std::string_view digits = s;
  if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) digits.remove_prefix(1);
  if (digits.empty() ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return false;
  }
  const char* first = s.data() + (s.front() == '+' ? 1 : 0);
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), value);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool IsDoubleText(std::string_view s, double& value) {
  if (s.empty()) return false;
  const char c = s.front();
  if (!(c == '-' || c == '+' || c == '.' || (c >= '0' && c <= '9'))) return false;
  if (s == ".inf" || s == "+.inf") return value = std::numeric_limits<double>::infinity(), true;
  if (s == "-.inf") return value = -std::numeric_limits<double>::infinity(), true;
  const char* first = s.data() + (c == '+' ? 1 : 0);
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), value);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// The value of a plain or quoted scalar whose text needs no more substitution.
component::ParamValue InferScalar(const std::string& text, bool quoted) {
  if (quoted) return text;
  bool b = false;
  std::int64_t i = 0;
  double d = 0;
  if (IsBoolText(text, b)) return b;
  if (IsIntText(text, i)) return i;
  if (IsDoubleText(text, d)) return d;
  return text;
}

bool IsQuoted(const YAML::Node& node) {
  return node.Tag() == "!";
}

std::optional<component::ParamValue> ToParamValueNoSubst(const YAML::Node& node,
                                                         const SourceLocation& at,
                                                         const Context& ctx);

std::optional<component::ParamValue> ListToParamValue(
    const std::vector<component::ParamValue>& items, const SourceLocation& at, const Context& ctx) {
  bool all_numbers = true, all_strings = true;
  for (const auto& v : items) {
    const auto t = component::TypeOf(v);
    all_numbers =
        all_numbers && (t == component::ParamType::kInt || t == component::ParamType::kDouble);
    all_strings = all_strings && t == component::ParamType::kString;
  }
  if (items.empty() || all_numbers) {
    std::vector<double> out;
    for (const auto& v : items) {
      out.push_back(std::holds_alternative<double>(v)
                        ? std::get<double>(v)
                        : static_cast<double>(std::get<std::int64_t>(v)));
    }
    return out;
  }
  if (all_strings) {
    std::vector<std::string> out;
    for (const auto& v : items)
      out.push_back(std::get<std::string>(v));
    return out;
  }
  ctx.Error(at, "a list must hold only numbers or only strings");
  return std::nullopt;
}

std::optional<component::ParamValue> ToParamValueNoSubst(const YAML::Node& node,
                                                         const SourceLocation& at,
                                                         const Context& ctx) {
  if (node.IsScalar()) return InferScalar(node.Scalar(), IsQuoted(node));
  if (node.IsSequence()) {
    std::vector<component::ParamValue> items;
    for (const auto& item : node) {
      if (!item.IsScalar()) {
        ctx.Error(at, "a list value must hold scalars only");
        return std::nullopt;
      }
      items.push_back(InferScalar(item.Scalar(), IsQuoted(item)));
    }
    return ListToParamValue(items, at, ctx);
  }
  if (node.IsMap()) {
    ctx.Error(at, "a parameter value must be a scalar or a list, not a map");
    return std::nullopt;
  }
  ctx.Error(at, "the parameter has no value");
  return std::nullopt;
}

}  // namespace

std::optional<component::ParamValue> TextToParamValue(
    std::string_view text, const std::map<std::string, std::string>& args, const SourceLocation& at,
    const Context& ctx) {
  const auto substituted = Substitute(text, args, at, ctx);
  if (!substituted) return std::nullopt;
  YAML::Node node;
  try {
    node = YAML::Load(*substituted);
  } catch (const YAML::Exception& e) {
    ctx.Error(at, fmt::format("cannot read '{}' as a value: {}", *substituted, e.msg));
    return std::nullopt;
  }
  if (node.IsNull()) return std::string();  // an empty attribute is the empty string
  return ToParamValueNoSubst(node, at, ctx);
}

std::optional<component::ParamValue> ToParamValue(const YAML::Node& node,
                                                  const std::map<std::string, std::string>& args,
                                                  const SourceLocation& at, const Context& ctx) {
  if (node.IsScalar()) {
    if (IsQuoted(node)) {
      auto s = Substitute(node.Scalar(), args, at, ctx);
      if (!s) return std::nullopt;
      return component::ParamValue(std::move(*s));
    }
    if (node.Scalar().find("$(") != std::string::npos)
      return TextToParamValue(node.Scalar(), args, at, ctx);
    return InferScalar(node.Scalar(), false);
  }
  if (node.IsSequence()) {
    std::vector<component::ParamValue> items;
    for (const auto& item : node) {
      if (!item.IsScalar()) {
        ctx.Error(at, "a list value must hold scalars only");
        return std::nullopt;
      }
      auto s = Substitute(item.Scalar(), args, at, ctx);
      if (!s) return std::nullopt;
      items.push_back(InferScalar(*s, IsQuoted(item)));
    }
    return ListToParamValue(items, at, ctx);
  }
  return ToParamValueNoSubst(node, at, ctx);
}

std::optional<RestartPolicy> ParseRestartPolicy(std::string_view text) {
  if (text == "never") return RestartPolicy::kNever;
  if (text == "on-failure" || text == "on_failure") return RestartPolicy::kOnFailure;
  return std::nullopt;
}

namespace {
std::string ReadFile(const std::filesystem::path& file, bool& ok) {
  std::ifstream in(file, std::ios::binary);
  ok = static_cast<bool>(in);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

GraphModel LoadFileIn(const std::filesystem::path& file, const Overrides& overrides,
                      const SourceLocation& at, Context& ctx) {
  const std::string name = file.string();
  std::error_code ec;
  const std::string canonical = std::filesystem::weakly_canonical(file, ec).string();
  if (std::find(ctx.include_stack.begin(), ctx.include_stack.end(), canonical) !=
      ctx.include_stack.end()) {
    ctx.Error(at,
              fmt::format("include cycle: '{}' includes itself (directly or indirectly)", name));
    return GraphModel{
        .file = name, .security = {}, .arguments = {}, .processes = {}, .external = {}};
  }
  // Only a regular file is read: an include of a device or a FIFO (/dev/zero, /dev/stdin) would
  // never end.
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec)) {
    ctx.Error(at, fmt::format("cannot read graph file '{}': not a regular file", name));
    return GraphModel{
        .file = name, .security = {}, .arguments = {}, .processes = {}, .external = {}};
  }
  bool ok = false;
  const std::string text = ReadFile(file, ok);
  if (!ok) {
    ctx.Error(at, fmt::format("cannot read graph file '{}'", name));
    return GraphModel{
        .file = name, .security = {}, .arguments = {}, .processes = {}, .external = {}};
  }
  const std::string ext = file.extension().string();
  ctx.include_stack.push_back(canonical);
  GraphModel model;
  if (ext == ".yaml" || ext == ".yml") {
    model = LoadYamlIn(text, name, overrides, ctx);
  } else if (ext == ".xml") {
    model = LoadXmlIn(text, name, overrides, ctx);
  } else {
    ctx.Error(at, fmt::format("'{}': a graph file ends in .yaml, .yml or .xml", name));
    model.file = name;
  }
  ctx.include_stack.pop_back();
  return model;
}

void AddProcess(ProcessDecl process, GraphModel& model, const std::string& file,
                const Context& ctx) {
  for (auto& existing : model.processes) {
    if (existing.name != process.name || process.name.empty()) continue;
    if (existing.location.file == file) {
      ctx.Error(process.location, fmt::format("duplicate process name '{}' (first at {})",
                                              process.name, existing.location.ToString()));
      return;
    }
    for (auto& c : process.components)
      existing.components.push_back(std::move(c));
    return;
  }
  model.processes.push_back(std::move(process));
}

void SetSecurity(const std::string& directory, const SourceLocation& at, GraphModel& model,
                 const Context& ctx) {
  if (ctx.include_stack.size() > 1) {
    // An included graph's empty setting (e.g. its `$(arg security)` left at "") means nothing.
    if (!directory.empty())
      ctx.Error(at, "'security' is set by the top-level graph only, not by an included file");
    return;
  }
  std::filesystem::path path(directory);
  if (!directory.empty() && path.is_relative())
    path = (std::filesystem::path(model.file).parent_path() / path).lexically_normal();
  model.security = SecuritySetting{directory.empty() ? "" : path.string(), at};
}

void LoadInclude(const std::string& including_file, const std::string& include_file,
                 const Overrides& overrides, const SourceLocation& at, GraphModel& into,
                 Context& ctx) {
  std::filesystem::path path(include_file);
  if (path.is_relative())
    path = (std::filesystem::path(including_file).parent_path() / path).lexically_normal();
  GraphModel included = LoadFileIn(path, overrides, at, ctx);
  for (auto& process : included.processes) {
    auto it = std::find_if(into.processes.begin(), into.processes.end(),
                           [&](const ProcessDecl& p) { return p.name == process.name; });
    if (it == into.processes.end()) {
      into.processes.push_back(std::move(process));
    } else {
      for (auto& c : process.components)
        it->components.push_back(std::move(c));
    }
  }
  for (auto& topic : included.external)
    into.external.push_back(std::move(topic));
}

}  // namespace internal

GraphModel LoadGraph(const std::filesystem::path& file, const ArgumentValues& args,
                     std::vector<Diagnostic>& errors) {
  internal::Context ctx{&errors, {}};
  return internal::LoadFileIn(file, internal::Overrides{args, {}},
                              SourceLocation{file.string(), 1, 1}, ctx);
}

GraphModel LoadYamlGraph(std::string_view text, const std::string& file, const ArgumentValues& args,
                         std::vector<Diagnostic>& errors) {
  internal::Context ctx{&errors, {}};
  return internal::LoadYamlIn(text, file, internal::Overrides{args, {}}, ctx);
}

GraphModel LoadXmlGraph(std::string_view text, const std::string& file, const ArgumentValues& args,
                        std::vector<Diagnostic>& errors) {
  internal::Context ctx{&errors, {}};
  return internal::LoadXmlIn(text, file, internal::Overrides{args, {}}, ctx);
}

GraphModel LoadGraphOrThrow(const std::filesystem::path& file, const ArgumentValues& args) {
  std::vector<Diagnostic> errors;
  GraphModel model = LoadGraph(file, args, errors);
  if (!errors.empty()) throw GraphError(std::move(errors));
  return model;
}

void ParseArgumentAssignment(std::string_view assignment, ArgumentValues& args) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw InputError(fmt::format("--arg '{}': expected NAME=VALUE", assignment));
  }
  args[std::string(assignment.substr(0, eq))] = std::string(assignment.substr(eq + 1));
}

}  // namespace ambidex::graph
