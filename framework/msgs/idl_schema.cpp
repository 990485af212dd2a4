#include "framework/msgs/idl_schema.hpp"

#include <regex>
#include <sstream>

namespace ambidex::msgs {
namespace {

const internal::IdlSource* FindSource(std::string_view path) {
  for (const auto& s : internal::IdlSources())
    if (path == s.path) return &s;
  return nullptr;
}

/// Appends the file at `path` after its includes, each file once.
void AppendWithIncludes(const internal::IdlSource& source, std::vector<std::string_view>& done,
                        std::string& out) {
  for (const auto d : done)
    if (d == source.path) return;
  done.push_back(source.path);
  static const std::regex include(R"re(^\s*#\s*include\s*"([^"]+)")re");
  std::istringstream in(source.text);
  std::string body;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, include)) {
      if (const auto* dep = FindSource(m[1].str())) AppendWithIncludes(*dep, done, out);
      continue;
    }
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '#') continue;  // #ifndef, #define, #endif
    body += line;
    body += '\n';
  }
  out += body;
}

}  // namespace

std::string IdlSchema(std::string_view type_name) {
  const auto sep = type_name.rfind("::");
  const std::string name(sep == std::string_view::npos ? type_name : type_name.substr(sep + 2));
  const std::regex declares("\\b(struct|enum|union)\\s+" + name + "\\b");
  for (const auto& source : internal::IdlSources()) {
    if (!std::regex_search(source.text, declares)) continue;
    std::vector<std::string_view> done;
    std::string out;
    AppendWithIncludes(source, done, out);
    return out;
  }
  return "";
}

}  // namespace ambidex::msgs
