// The YAML syntax of the graph schema (docs/graphs.md), read with yaml-cpp; every node carries
// its Mark, so every diagnostic has the line and column of the key or value it is about.
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "framework/runtime/graph/loader_internal.hpp"

namespace ambidex::graph::internal {
namespace {

class YamlReader {
 public:
  YamlReader(std::string file, Context& ctx) : file_(std::move(file)), ctx_(ctx) {}

  SourceLocation At(const YAML::Node& node, const SourceLocation& fallback = {}) const {
    const YAML::Mark m = node.Mark();
    if (m.line < 0) return fallback.file.empty() ? SourceLocation{file_, 1, 1} : fallback;
    return SourceLocation{file_, m.line + 1, m.column + 1};
  }

  // Checks that `node` is a map with only `allowed` keys (each once); reports the others.
  bool CheckMap(const YAML::Node& node, const SourceLocation& at, std::string_view what,
                const std::set<std::string>& allowed) {
    if (!node.IsMap()) {
      ctx_.Error(at, fmt::format("{} must be a map", what));
      return false;
    }
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) {
        ctx_.Error(At(kv.first), fmt::format("duplicate key '{}' in {}", key, what));
      } else if (allowed.count(key) == 0) {
        std::string known;
        for (const auto& k : allowed)
          known += (known.empty() ? "" : ", ") + k;
        ctx_.Error(At(kv.first),
                   fmt::format("unknown key '{}' in {} (expected one of: {})", key, what, known));
      }
    }
    return true;
  }

  // A scalar string field with substitution; nullopt (and an error) when missing or not a scalar.
  std::optional<std::string> String(const YAML::Node& map, const char* key,
                                    const SourceLocation& owner, std::string_view what,
                                    bool required = true) {
    const YAML::Node node = map[key];
    if (!node) {
      if (required) ctx_.Error(owner, fmt::format("{} has no '{}'", what, key));
      return std::nullopt;
    }
    if (!node.IsScalar()) {
      ctx_.Error(At(node, owner), fmt::format("'{}' of {} must be a string", key, what));
      return std::nullopt;
    }
    return Substitute(node.Scalar(), args_, At(node, owner), ctx_);
  }

  GraphModel Load(std::string_view text, const Overrides& overrides) {
    GraphModel model;
    model.file = file_;
    YAML::Node root;
    try {
      root = YAML::Load(std::string(text));
    } catch (const YAML::ParserException& e) {
      ctx_.Error(SourceLocation{file_, e.mark.line + 1, e.mark.column + 1},
                 fmt::format("YAML syntax: {}", e.msg));
      return model;
    }
    const SourceLocation top{file_, 1, 1};
    if (root.IsNull()) {
      ctx_.Error(top, "the graph file is empty");
      return model;
    }
    if (!CheckMap(root, At(root, top), "the graph",
                  {"args", "include", "processes", "security", "external"}))
      return model;

    if (const YAML::Node args = root["args"]) ReadArgs(args, model);
    args_ = ResolveArguments(model.arguments, overrides, file_, ctx_);
    if (root["security"]) {
      if (const auto dir = String(root, "security", top, "the graph"))
        SetSecurity(*dir, At(root["security"], top), model, ctx_);
    }
    if (const YAML::Node external = root["external"]) ReadExternal(external, model);
    if (const YAML::Node includes = root["include"]) ReadIncludes(includes, model);
    if (const YAML::Node processes = root["processes"]) {
      if (!processes.IsSequence()) {
        ctx_.Error(At(processes, top), "'processes' must be a list");
      } else {
        for (const auto& p : processes)
          ReadProcess(p, model);
      }
    } else if (!root["include"]) {
      ctx_.Error(top, "the graph has no 'processes'");
    }
    return model;
  }

 private:
  void ReadArgs(const YAML::Node& args, GraphModel& model) {
    if (!args.IsMap()) {
      ctx_.Error(At(args), "'args' must be a map of name: default or name: {default, description}");
      return;
    }
    std::set<std::string> seen;
    for (const auto& kv : args) {
      ArgumentDecl decl;
      decl.name = kv.first.Scalar();
      decl.location = At(kv.first);
      if (!seen.insert(decl.name).second) {
        ctx_.Error(decl.location, fmt::format("argument '{}' is declared twice", decl.name));
        continue;
      }
      const YAML::Node& v = kv.second;
      if (v.IsScalar()) {
        decl.has_default = true;
        decl.default_value = v.Scalar();
      } else if (v.IsMap()) {
        CheckMap(v, At(v, decl.location), fmt::format("argument '{}'", decl.name),
                 {"default", "description"});
        if (const YAML::Node d = v["default"]) {
          if (d.IsScalar()) {
            decl.has_default = true;
            decl.default_value = d.Scalar();
          } else if (d.IsSequence()) {
            decl.has_default = true;
            YAML::Emitter out;
            out << YAML::Flow << d;
            decl.default_value = out.c_str();
          } else {
            ctx_.Error(At(d, decl.location),
                       fmt::format("the default of argument '{}' must be a scalar", decl.name));
          }
        }
        if (const YAML::Node d = v["description"]) decl.description = d.Scalar();
      } else if (!v.IsNull()) {
        ctx_.Error(At(v, decl.location),
                   fmt::format("argument '{}' must be a default value or a map", decl.name));
      }
      model.arguments.push_back(std::move(decl));
    }
  }

  void ReadExternal(const YAML::Node& external, GraphModel& model) {
    if (!external.IsSequence()) {
      ctx_.Error(At(external), "'external' must be a list of topic names");
      return;
    }
    for (const auto& t : external) {
      const SourceLocation at = At(t);
      if (!t.IsScalar()) {
        ctx_.Error(at, "an 'external' entry must be a topic name");
        continue;
      }
      if (auto topic = Substitute(t.Scalar(), args_, at, ctx_)) {
        model.external.push_back({*topic, at});
      }
    }
  }

  void ReadIncludes(const YAML::Node& includes, GraphModel& model) {
    if (!includes.IsSequence()) {
      ctx_.Error(At(includes), "'include' must be a list of {file, args}");
      return;
    }
    for (const auto& inc : includes) {
      const SourceLocation at = At(inc);
      if (!CheckMap(inc, at, "an include", {"file", "args"})) continue;
      const auto file = String(inc, "file", at, "an include");
      Overrides overrides;
      if (const YAML::Node a = inc["args"]) {
        if (!a.IsMap()) {
          ctx_.Error(At(a, at), "'args' of an include must be a map of name: value");
        } else {
          for (const auto& kv : a) {
            const SourceLocation key_at = At(kv.first, at);
            if (!kv.second.IsScalar()) {
              ctx_.Error(At(kv.second, key_at),
                         fmt::format("include argument '{}' must be a scalar", kv.first.Scalar()));
              continue;
            }
            if (auto value = Substitute(kv.second.Scalar(), args_, At(kv.second, key_at), ctx_)) {
              overrides.values[kv.first.Scalar()] = *value;
              overrides.locations[kv.first.Scalar()] = key_at;
            }
          }
        }
      }
      if (file) LoadInclude(file_, *file, overrides, at, model, ctx_);
    }
  }

  void ReadProcess(const YAML::Node& node, GraphModel& model) {
    ProcessDecl process;
    process.location = At(node);
    if (!CheckMap(node, process.location, "a process",
                  {"name", "components", "restart", "max_restarts"}))
      return;
    if (auto name = String(node, "name", process.location, "a process")) process.name = *name;
    if (auto restart = String(node, "restart", process.location, "a process", false)) {
      if (auto policy = ParseRestartPolicy(*restart)) {
        process.restart = *policy;
      } else {
        ctx_.Error(At(node["restart"]),
                   fmt::format("restart policy '{}' is not one of: never, on-failure", *restart));
      }
    }
    if (const YAML::Node m = node["max_restarts"]) {
      const auto value = ToParamValue(m, args_, At(m), ctx_);
      if (value && std::holds_alternative<std::int64_t>(*value) &&
          std::get<std::int64_t>(*value) >= 0) {
        process.max_restarts = static_cast<int>(std::get<std::int64_t>(*value));
      } else if (value) {
        ctx_.Error(At(m), "'max_restarts' must be an integer >= 0");
      }
    }
    if (const YAML::Node components = node["components"]) {
      if (!components.IsSequence()) {
        ctx_.Error(At(components, process.location), "'components' must be a list");
      } else {
        for (const auto& c : components)
          ReadComponent(c, process);
      }
    }
    AddProcess(std::move(process), model, file_, ctx_);
  }

  void ReadComponent(const YAML::Node& node, ProcessDecl& process) {
    ComponentDecl c;
    c.location = At(node);
    if (!CheckMap(node, c.location, "a component", {"type", "name", "parameters", "remaps"}))
      return;
    if (auto type = String(node, "type", c.location, "a component")) {
      c.type = *type;
      c.type_location = At(node["type"], c.location);
    }
    if (auto name = String(node, "name", c.location, "a component")) {
      c.name = *name;
      c.name_location = At(node["name"], c.location);
    }
    const std::string what = c.name.empty() ? "a component" : fmt::format("component '{}'", c.name);
    if (const YAML::Node params = node["parameters"]) {
      if (!params.IsMap()) {
        ctx_.Error(At(params, c.location), fmt::format("'parameters' of {} must be a map", what));
      } else {
        for (const auto& kv : params) {
          ParameterSetting setting;
          const std::string key = kv.first.Scalar();
          setting.key_location = At(kv.first, c.location);
          setting.value_location = At(kv.second, setting.key_location);
          if (c.parameters.count(key) != 0) {
            ctx_.Error(setting.key_location,
                       fmt::format("parameter '{}' of {} is set twice", key, what));
            continue;
          }
          if (auto value = ToParamValue(kv.second, args_, setting.value_location, ctx_)) {
            setting.value = std::move(*value);
            c.parameters.emplace(key, std::move(setting));
          }
        }
      }
    }
    if (const YAML::Node remaps = node["remaps"]) {
      if (!remaps.IsMap()) {
        ctx_.Error(At(remaps, c.location),
                   fmt::format("'remaps' of {} must be a map of port: topic", what));
      } else {
        for (const auto& kv : remaps) {
          const std::string port = kv.first.Scalar();
          const SourceLocation at = At(kv.first, c.location);
          if (c.remaps.count(port) != 0) {
            ctx_.Error(at, fmt::format("port '{}' of {} is remapped twice", port, what));
            continue;
          }
          if (!kv.second.IsScalar() || kv.second.Scalar().empty()) {
            ctx_.Error(At(kv.second, at),
                       fmt::format("the remap of port '{}' must be a topic name", port));
            continue;
          }
          if (auto topic = Substitute(kv.second.Scalar(), args_, At(kv.second, at), ctx_)) {
            c.remaps.emplace(port, RemapSetting{*topic, at});
          }
        }
      }
    }
    process.components.push_back(std::move(c));
  }

  std::string file_;
  Context& ctx_;
  std::map<std::string, std::string> args_;
};

}  // namespace

GraphModel LoadYamlIn(std::string_view text, const std::string& file, const Overrides& overrides,
                      Context& ctx) {
  return YamlReader(file, ctx).Load(text, overrides);
}

}  // namespace ambidex::graph::internal
