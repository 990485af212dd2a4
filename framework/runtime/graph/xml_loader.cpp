// The XML syntax of the graph schema (docs/graphs.md), read with tinyxml2. tinyxml2 gives line
// numbers only; the column is derived from the text: the n-th element or attribute of a name met
// on a line (in document order) is the n-th occurrence of "<name" or "name=" on that line.
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <tinyxml2.h>

#include "framework/runtime/graph/loader_internal.hpp"

namespace ambidex::graph::internal {
namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;

class XmlReader {
 public:
  XmlReader(std::string file, Context& ctx) : file_(std::move(file)), ctx_(ctx) {}

  GraphModel Load(std::string_view text, const Overrides& overrides) {
    GraphModel model;
    model.file = file_;
    std::istringstream in{std::string(text)};
    for (std::string line; std::getline(in, line);)
      lines_.push_back(line);
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
      ctx_.Error(SourceLocation{file_, std::max(1, doc.ErrorLineNum()), 1},
                 fmt::format("XML syntax: {}", doc.ErrorStr() ? doc.ErrorStr() : "parse error"));
      return model;
    }
    const XMLElement* root = doc.RootElement();
    if (root == nullptr) {
      ctx_.Error(SourceLocation{file_, 1, 1}, "the graph file is empty");
      return model;
    }
    const SourceLocation root_at = At(root);
    if (std::string_view(root->Name()) != "graph") {
      ctx_.Error(root_at, fmt::format("the root element must be <graph>, not <{}>", root->Name()));
      return model;
    }
    CheckAttributes(root, {"security"});
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (std::string_view(e->Name()) == "arg") ReadArg(e, model);
    }
    args_ = ResolveArguments(model.arguments, overrides, file_, ctx_);
    if (root->FindAttribute("security") != nullptr) {
      if (const auto dir = Attr(root, "security"))
        SetSecurity(*dir, AttrAt(root, "security"), model, ctx_);
    }
    // As in YAML: includes are merged first, then the file's own processes.
    bool has_process = false, has_include = false;
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      if (std::string_view(e->Name()) == "include") {
        has_include = true;
        ReadInclude(e, model);
      }
    }
    for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string_view name = e->Name();
      if (name == "arg" || name == "include") continue;
      if (name == "process") {
        has_process = true;
        ReadProcess(e, model);
      } else if (name == "external") {
        CheckAttributes(e, {"topic"});
        if (const auto topic = Attr(e, "topic")) model.external.push_back({*topic, At(e)});
      } else {
        ctx_.Error(At(e), fmt::format("unknown element <{}> in <graph> (expected one of: arg, "
                                      "include, process, external)",
                                      name));
      }
    }
    if (!has_process && !has_include) ctx_.Error(root_at, "the graph has no <process>");
    return model;
  }

 private:
  // Locations are computed once per element and attribute (each consumes one occurrence).
  SourceLocation At(const XMLElement* e) {
    const int line = e->GetLineNum();
    auto it = element_columns_.find(e);
    if (it == element_columns_.end()) {
      it = element_columns_.emplace(e, Column(line, std::string("<") + e->Name(), 0)).first;
    }
    return SourceLocation{file_, line, it->second};
  }

  SourceLocation At(const XMLElement* owner, const XMLAttribute* a) {
    const int line = a->GetLineNum();
    auto it = attribute_columns_.find(a);
    if (it == attribute_columns_.end()) {
      const SourceLocation owner_at = At(owner);
      const int from = line == owner_at.line ? owner_at.column : 0;
      it = attribute_columns_
               .emplace(a, Column(line, std::string(a->Name()) + "=", from, /*attribute=*/true))
               .first;
    }
    return SourceLocation{file_, line, it->second};
  }

  // 1-based column of the next unconsumed occurrence of `needle` on `line` after column `from`.
  int Column(int line, const std::string& needle, int from, bool attribute = false) {
    if (line < 1 || static_cast<std::size_t>(line) > lines_.size()) return 1;
    const std::string& text = lines_[line - 1];
    // Elements consume occurrences in document order; an attribute is the first match after its
    // element's "<name" (attributes precede the element's children in the text).
    std::size_t scratch = 0;
    std::size_t& next = attribute ? scratch : consumed_[{line, needle}];
    std::size_t pos =
        std::max<std::size_t>(next, from > 0 ? static_cast<std::size_t>(from - 1) : 0);
    while (true) {
      pos = text.find(needle, pos);
      if (pos == std::string::npos) return 1;
      const bool boundary = !attribute || pos == 0 || text[pos - 1] == ' ' || text[pos - 1] == '\t';
      const char after = pos + needle.size() < text.size() ? text[pos + needle.size()] : ' ';
      const bool end_ok =
          attribute || after == ' ' || after == '>' || after == '/' || after == '\t';
      if (boundary && end_ok) break;
      ++pos;
    }
    next = pos + 1;
    return static_cast<int>(pos) + 1;
  }

  void CheckAttributes(const XMLElement* e, const std::set<std::string>& allowed) {
    for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      if (allowed.count(a->Name()) == 0) {
        std::string known;
        for (const auto& k : allowed)
          known += (known.empty() ? "" : ", ") + k;
        ctx_.Error(At(e, a), fmt::format("unknown attribute '{}' of <{}> (expected one of: {})",
                                         a->Name(), e->Name(), known.empty() ? "none" : known));
      }
    }
  }

  void NoChildren(const XMLElement* e) {
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      ctx_.Error(At(c), fmt::format("unknown element <{}> in <{}> (it has no child elements)",
                                    c->Name(), e->Name()));
    }
  }

  // A required (or optional) attribute, substituted.
  std::optional<std::string> Attr(const XMLElement* e, const char* name, bool required = true,
                                  bool substitute = true) {
    const XMLAttribute* a = e->FindAttribute(name);
    if (a == nullptr) {
      if (required) ctx_.Error(At(e), fmt::format("<{}> has no '{}' attribute", e->Name(), name));
      return std::nullopt;
    }
    if (!substitute) return std::string(a->Value());
    return Substitute(a->Value(), args_, At(e, a), ctx_);
  }

  SourceLocation AttrAt(const XMLElement* e, const char* name) {
    const XMLAttribute* a = e->FindAttribute(name);
    return a ? At(e, a) : At(e);
  }

  void ReadArg(const XMLElement* e, GraphModel& model) {
    CheckAttributes(e, {"name", "default", "description"});
    NoChildren(e);
    ArgumentDecl decl;
    decl.location = At(e);
    const auto name = Attr(e, "name", true, false);
    if (!name) return;
    decl.name = *name;
    for (const auto& other : model.arguments) {
      if (other.name == decl.name) {
        ctx_.Error(decl.location, fmt::format("argument '{}' is declared twice", decl.name));
        return;
      }
    }
    if (const auto d = Attr(e, "default", false, false)) {
      decl.has_default = true;
      decl.default_value = *d;
    }
    if (const auto d = Attr(e, "description", false, false)) decl.description = *d;
    // Locations of the graph's arguments point at their name, as in YAML.
    decl.location = AttrAt(e, "name");
    model.arguments.push_back(std::move(decl));
  }

  void ReadInclude(const XMLElement* e, GraphModel& model) {
    CheckAttributes(e, {"file"});
    const SourceLocation at = At(e);
    const auto file = Attr(e, "file");
    Overrides overrides;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string_view(c->Name()) != "arg") {
        ctx_.Error(At(c),
                   fmt::format("unknown element <{}> in <include> (expected: arg)", c->Name()));
        continue;
      }
      At(c);
      CheckAttributes(c, {"name", "value"});
      const auto name = Attr(c, "name", true, false);
      const auto value = Attr(c, "value");
      if (name && value) {
        overrides.values[*name] = *value;
        overrides.locations[*name] = AttrAt(c, "name");
      }
    }
    if (file) LoadInclude(file_, *file, overrides, at, model, ctx_);
  }

  void ReadProcess(const XMLElement* e, GraphModel& model) {
    ProcessDecl process;
    process.location = At(e);
    CheckAttributes(e, {"name", "restart", "max_restarts"});
    if (auto name = Attr(e, "name")) process.name = *name;
    if (auto restart = Attr(e, "restart", false)) {
      if (auto policy = ParseRestartPolicy(*restart)) {
        process.restart = *policy;
      } else {
        ctx_.Error(AttrAt(e, "restart"),
                   fmt::format("restart policy '{}' is not one of: never, on-failure", *restart));
      }
    }
    if (const XMLAttribute* m = e->FindAttribute("max_restarts")) {
      const auto value = TextToParamValue(m->Value(), args_, At(e, m), ctx_);
      if (value && std::holds_alternative<std::int64_t>(*value) &&
          std::get<std::int64_t>(*value) >= 0) {
        process.max_restarts = static_cast<int>(std::get<std::int64_t>(*value));
      } else if (value) {
        ctx_.Error(At(e, m), "'max_restarts' must be an integer >= 0");
      }
    }
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string_view(c->Name()) == "component") {
        ReadComponent(c, process);
      } else {
        ctx_.Error(At(c), fmt::format("unknown element <{}> in <process> (expected: component)",
                                      c->Name()));
      }
    }
    AddProcess(std::move(process), model, file_, ctx_);
  }

  void ReadComponent(const XMLElement* e, ProcessDecl& process) {
    ComponentDecl c;
    c.location = At(e);
    CheckAttributes(e, {"type", "name"});
    if (auto type = Attr(e, "type")) {
      c.type = *type;
      c.type_location = AttrAt(e, "type");
    }
    if (auto name = Attr(e, "name")) {
      c.name = *name;
      c.name_location = AttrAt(e, "name");
    }
    const std::string what = c.name.empty() ? "a component" : fmt::format("component '{}'", c.name);
    for (const XMLElement* child = e->FirstChildElement(); child;
         child = child->NextSiblingElement()) {
      const std::string_view kind = child->Name();
      At(child);
      if (kind == "param") {
        CheckAttributes(child, {"name", "value", "type"});
        NoChildren(child);
        const auto name = Attr(child, "name", true, false);
        const XMLAttribute* value = child->FindAttribute("value");
        if (!name) continue;
        ParameterSetting setting;
        setting.key_location = AttrAt(child, "name");
        setting.value_location = value ? At(child, value) : setting.key_location;
        if (value == nullptr) {
          ctx_.Error(setting.key_location,
                     fmt::format("<param name=\"{}\"> has no 'value' attribute", *name));
          continue;
        }
        if (c.parameters.count(*name) != 0) {
          ctx_.Error(setting.key_location,
                     fmt::format("parameter '{}' of {} is set twice", *name, what));
          continue;
        }
        std::optional<component::ParamValue> v;
        if (const auto type = Attr(child, "type", false, false)) {
          if (*type != "string") {
            ctx_.Error(AttrAt(child, "type"),
                       fmt::format("<param type=\"{}\">: only type=\"string\" is supported "
                                   "(other types follow from the value)",
                                   *type));
            continue;
          }
          if (auto s = Substitute(value->Value(), args_, setting.value_location, ctx_))
            v = component::ParamValue(*s);
        } else {
          v = TextToParamValue(value->Value(), args_, setting.value_location, ctx_);
        }
        if (v) {
          setting.value = std::move(*v);
          c.parameters.emplace(*name, std::move(setting));
        }
      } else if (kind == "remap") {
        CheckAttributes(child, {"from", "to"});
        NoChildren(child);
        const auto from = Attr(child, "from", true, false);
        const auto to = Attr(child, "to");
        if (!from || !to) continue;
        const SourceLocation at = AttrAt(child, "from");
        if (c.remaps.count(*from) != 0) {
          ctx_.Error(at, fmt::format("port '{}' of {} is remapped twice", *from, what));
          continue;
        }
        if (to->empty()) {
          ctx_.Error(AttrAt(child, "to"),
                     fmt::format("the remap of port '{}' must be a topic name", *from));
          continue;
        }
        c.remaps.emplace(*from, RemapSetting{*to, at});
      } else {
        ctx_.Error(
            At(child),
            fmt::format("unknown element <{}> in <component> (expected one of: param, remap)",
                        kind));
      }
    }
    process.components.push_back(std::move(c));
  }

  std::string file_;
  Context& ctx_;
  std::vector<std::string> lines_;
  std::map<std::pair<int, std::string>, std::size_t> consumed_;
  std::map<const XMLElement*, int> element_columns_;
  std::map<const XMLAttribute*, int> attribute_columns_;
  std::map<std::string, std::string> args_;
};

}  // namespace

GraphModel LoadXmlIn(std::string_view text, const std::string& file, const Overrides& overrides,
                     Context& ctx) {
  return XmlReader(file, ctx).Load(text, overrides);
}

}  // namespace ambidex::graph::internal
