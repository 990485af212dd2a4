#include "tools/report/demo_sweep.hpp"

#include <algorithm>
#include <charconv>
#include <set>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::report {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
    s.remove_suffix(1);
  return s;
}

std::uint64_t ParseSeed(std::string_view text, std::string_view option, std::string_view item) {
  text = Trim(text);
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw InputError(
        fmt::format("{}: '{}' in '{}' is not a non-negative integer seed", option, text, item));
  }
  return value;
}

}  // namespace

std::vector<std::uint64_t> ParseSeedList(std::string_view text, std::string_view option) {
  if (Trim(text).empty()) throw InputError(fmt::format("{}: empty seed list", option));
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  const auto add = [&](std::uint64_t s, std::string_view item) {
    if (!seen.insert(s).second)
      throw InputError(fmt::format("{}: seed {} appears twice ('{}')", option, s, item));
    if (seeds.size() >= kMaxSeeds)
      throw InputError(fmt::format("{}: more than {} seeds", option, kMaxSeeds));
    seeds.push_back(s);
  };
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t comma = text.find(',', begin);
    if (comma == std::string_view::npos) comma = text.size();
    const std::string_view item = Trim(text.substr(begin, comma - begin));
    if (item.empty()) throw InputError(fmt::format("{}: empty item in '{}'", option, text));
    const std::size_t dash = item.find('-');
    if (dash == std::string_view::npos) {
      add(ParseSeed(item, option, item), item);
    } else {
      const std::uint64_t first = ParseSeed(item.substr(0, dash), option, item);
      const std::uint64_t last = ParseSeed(item.substr(dash + 1), option, item);
      if (last < first)
        throw InputError(fmt::format("{}: range '{}' ends below its start", option, item));
      if (last - first >= kMaxSeeds)
        throw InputError(fmt::format("{}: more than {} seeds", option, kMaxSeeds));
      for (std::uint64_t s = first; s <= last; ++s)
        add(s, item);
    }
    begin = comma + 1;
  }
  return seeds;
}

double SuccessRate(const std::vector<SweepRun>& runs) {
  if (runs.empty()) return 0.0;
  const auto lifted =
      std::count_if(runs.begin(), runs.end(), [](const SweepRun& r) { return r.lifted; });
  return static_cast<double>(lifted) / static_cast<double>(runs.size());
}

nlohmann::json SweepJson(const std::string& scene, const std::vector<SweepRun>& runs) {
  nlohmann::json j;
  j["scene"] = scene;
  j["seeds"] = nlohmann::json::array();
  j["runs"] = nlohmann::json::array();
  int lifted = 0, marker_out = 0;
  double wall = 0.0, sim = 0.0;
  j["process"] = nlohmann::json::array();
  for (const SweepRun& r : runs) {
    j["seeds"].push_back(r.seed);
    j["runs"].push_back(r.summary);
    j["process"].push_back(
        {{"rss_kb", r.process.rss_kb}, {"fds", r.process.fds}, {"threads", r.process.threads}});
    lifted += r.lifted ? 1 : 0;
    wall += r.wall_s;
    sim += r.sim_s;
    const auto it = r.summary.find("marker_visible_at_close");
    if (it != r.summary.end() && it->is_boolean() && !it->get<bool>()) ++marker_out;
  }
  j["lifted"] = lifted;
  j["marker_out_of_view_at_close"] = marker_out;
  j["wall_s_total"] = wall;
  j["sim_s_total"] = sim;
  j["runs_total"] = runs.size();
  j["success_rate"] = SuccessRate(runs);
  return j;
}

std::string SweepText(const std::string& scene, const std::vector<SweepRun>& runs) {
  std::string out = fmt::format("grasp demo sweep on {}: {} seeds\n", scene, runs.size());
  int lifted = 0;
  for (const SweepRun& r : runs) {
    lifted += r.lifted ? 1 : 0;
    const std::string hand =
        r.eef.empty() ? "-" : fmt::format("{} / {}", r.eef, r.grasp.empty() ? "-" : r.grasp);
    const std::string error = r.final_tcp_error_mm >= 0.0
                                  ? fmt::format("{:.1f} mm", r.final_tcp_error_mm)
                                  : std::string("-");
    out += fmt::format("  seed {:<4} {:<8} {:<24} error {:<9} {:5.1f} s{}\n", r.seed,
                       r.lifted ? "lifted" : "FAILED", hand, error, r.wall_s,
                       r.lifted ? "" : "  " + r.outcome);
  }
  out += fmt::format("  success rate {}/{} ({:.0f} %)\n", lifted, runs.size(),
                     100.0 * SuccessRate(runs));
  return out;
}

}  // namespace ambidex::report
