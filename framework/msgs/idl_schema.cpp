#include "framework/msgs/idl_schema.hpp"

#include <mutex>
#include <regex>
#include <sstream>

namespace ambidex::msgs {
namespace {

struct OwnedSource {
  const void* owner;
  internal::IdlSource source;
};
std::mutex plugin_sources_mutex;
std::vector<OwnedSource> plugin_sources;

// The files to search, a plugin's first for a type outside ambidex::msgs (a plugin may declare
// a struct of the same short name as one of the framework's).
std::vector<internal::IdlSource> Sources(std::string_view type_name) {
  std::vector<internal::IdlSource> plugins;
  {
    std::lock_guard lock(plugin_sources_mutex);
    for (const OwnedSource& s : plugin_sources)
      plugins.push_back(s.source);
  }
  const auto& framework = internal::IdlSources();
  std::vector<internal::IdlSource> out;
  const bool own = type_name.starts_with("ambidex::msgs::");
  out.insert(out.end(), own ? framework.begin() : plugins.begin(),
             own ? framework.end() : plugins.end());
  out.insert(out.end(), own ? plugins.begin() : framework.begin(),
             own ? plugins.end() : framework.end());
  return out;
}

const internal::IdlSource* FindSource(const std::vector<internal::IdlSource>& sources,
                                      std::string_view path) {
  for (const auto& s : sources)
    if (path == s.path) return &s;
  return nullptr;
}

/// Appends the file at `path` after its includes, each file once.
void AppendWithIncludes(const std::vector<internal::IdlSource>& sources,
                        const internal::IdlSource& source, std::vector<std::string_view>& done,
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
      if (const auto* dep = FindSource(sources, m[1].str()))
        AppendWithIncludes(sources, *dep, done, out);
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
  const std::vector<internal::IdlSource> sources = Sources(type_name);
  for (const auto& source : sources) {
    if (!std::regex_search(source.text, declares)) continue;
    std::vector<std::string_view> done;
    std::string out;
    AppendWithIncludes(sources, source, done, out);
    return out;
  }
  return "";
}

void RegisterIdlSources(const void* owner, std::span<const internal::IdlSource> sources) {
  std::lock_guard lock(plugin_sources_mutex);
  for (const auto& s : sources)
    plugin_sources.push_back({owner, s});
}

void UnregisterIdlSources(const void* owner) {
  std::lock_guard lock(plugin_sources_mutex);
  std::erase_if(plugin_sources, [&](const OwnedSource& s) { return s.owner == owner; });
}

}  // namespace ambidex::msgs
