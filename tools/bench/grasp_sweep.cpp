#include "tools/bench/grasp_sweep.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "tools/bench/statistics.hpp"

namespace ambidex::bench {
namespace {

constexpr const char* kClassNames[kFailureClasses] = {
    "none",           "no_ik",       "timeout",       "stall",
    "collision_stop", "marker_lost", "object_pushed", "target_not_seen",
    "grasp_missed",   "lift_failed", "other"};

bool Contains(const std::string& s, std::string_view part) {
  return s.find(part) != std::string::npos;
}

/// A finite number of the summary, or NaN.
double Number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}

bool Flag(const nlohmann::json& j, const char* key, bool fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_boolean() ? it->get<bool>() : fallback;
}

/// The task's own stop (a failure it reported) as opposed to a run that went on to the end.
bool TaskStopped(const SweepRun& r) {
  return !r.lifted && !r.outcome.empty();
}

/// Figures of a set of runs.
nlohmann::json Figures(const std::vector<const GraspSweepRun*>& runs) {
  std::vector<double> errors, shifts, plan;
  std::array<int, kFailureClasses> classes{};
  int promised = 0, lifted = 0, below5 = 0, shift_below5 = 0, recovering = 0, recovered = 0;
  double max_shift_without_stop = 0.0;
  for (const GraspSweepRun* r : runs) {
    const SweepRun& s = r->run;
    promised += AsPromised(*r) ? 1 : 0;
    ++classes[static_cast<std::size_t>(ClassifyRun(s))];
    const double plan_ms = Number(s.summary, "planning_ms") + Number(s.summary, "smoothing_ms");
    if (std::isfinite(plan_ms) && !Contains(s.outcome, "plan failed")) plan.push_back(plan_ms);
    const double shift = Number(s.summary, "object_shift_mm");
    if (std::isfinite(shift) && !TaskStopped(s))
      max_shift_without_stop = std::max(max_shift_without_stop, shift);
    const auto recoveries = s.summary.find("recoveries");
    const bool recovering_run =
        recoveries != s.summary.end() && recoveries->is_array() && !recoveries->empty();
    recovering += recovering_run ? 1 : 0;
    if (!s.lifted) continue;
    ++lifted;
    recovered += recovering_run ? 1 : 0;
    if (s.final_tcp_error_mm >= 0.0) {
      errors.push_back(s.final_tcp_error_mm);
      below5 += s.final_tcp_error_mm < 5.0 ? 1 : 0;
    }
    if (std::isfinite(shift)) {
      shifts.push_back(shift);
      shift_below5 += shift < 5.0 ? 1 : 0;
    }
  }
  const auto summary = [](const std::vector<double>& v) {
    if (v.empty()) return nlohmann::json(nullptr);
    const Summary s = Summarize(v);
    return nlohmann::json{{"median", s.median}, {"p95", s.p95}, {"max", s.max}};
  };
  nlohmann::json cls = nlohmann::json::object();
  for (int c = 1; c < kFailureClasses; ++c)
    if (classes[static_cast<std::size_t>(c)] > 0)
      cls[kClassNames[c]] = classes[static_cast<std::size_t>(c)];
  const auto frac = [](int k, std::size_t n) {
    return n == 0 ? nlohmann::json(nullptr) : nlohmann::json(static_cast<double>(k) / n);
  };
  return {{"runs", runs.size()},
          {"as_promised", promised},
          {"rate", frac(promised, runs.size())},
          {"lifted", lifted},
          {"error_mm", summary(errors)},
          {"below_5mm", frac(below5, errors.size())},
          {"shift_mm", summary(shifts)},
          {"shift_below_5mm", frac(shift_below5, shifts.size())},
          {"max_shift_without_stop_mm", max_shift_without_stop},
          {"plan_ms", summary(plan)},
          {"recovering", recovering},
          {"recovered", recovered},
          {"classes", cls}};
}

std::map<std::string, std::vector<const GraspSweepRun*>> ByFamily(
    const std::vector<GraspSweepRun>& runs) {
  std::map<std::string, std::vector<const GraspSweepRun*>> out;
  for (const GraspSweepRun& r : runs)
    out[r.family].push_back(&r);
  return out;
}

std::vector<const GraspSweepRun*> Pooled(const std::vector<GraspSweepRun>& runs) {
  std::vector<const GraspSweepRun*> out;
  for (const GraspSweepRun& r : runs)
    if (!r.expect_failure) out.push_back(&r);
  return out;
}

std::string Rerun(const GraspSweepRun& r) {
  return fmt::format("ambidex demo {} --seed {}", r.scene_file, r.run.seed);
}

}  // namespace

std::string_view ToString(FailureClass c) {
  return kClassNames[static_cast<int>(c)];
}

FailureClass ClassifyRun(const SweepRun& run) {
  if (run.lifted) return FailureClass::kNone;
  // The first failure names the class; what the task's recovery met afterwards follows it in
  // parentheses ("... (recovery 1: ...)", "... (after 2 recovery attempts)").
  std::string m = run.outcome;
  for (const char* tail : {" (recovery ", " (after "})
    m = m.substr(0, m.find(tail));
  if (Contains(m, "target not seen") || Contains(m, "waiting_for_scene"))
    return FailureClass::kTargetNotSeen;
  if (Contains(m, "no_ik_solution")) return FailureClass::kNoIk;
  if (Contains(m, "stalled")) return FailureClass::kStall;
  if (Contains(m, "collision force")) return FailureClass::kCollisionStop;
  const double shift = Number(run.summary, "object_shift_mm");
  if (std::isfinite(shift) && shift > kPushedMm) return FailureClass::kObjectPushed;
  if (Contains(m, "timeout")) return FailureClass::kTimeout;
  if (Contains(m, "lift")) return FailureClass::kLiftFailed;
  if (Contains(m, "grasp not taken") || Contains(m, "object not lifted")) {
    return Flag(run.summary, "marker_visible_at_close", true) ? FailureClass::kGraspMissed
                                                              : FailureClass::kMarkerLost;
  }
  return FailureClass::kOther;
}

bool AsPromised(const GraspSweepRun& r) {
  if (r.expect_failure) return !r.run.lifted && ClassifyRun(r.run) == FailureClass::kNoIk;
  return r.run.lifted;
}

nlohmann::json GraspSweepJson(const std::vector<GraspSweepRun>& runs) {
  nlohmann::json j;
  j["families"] = nlohmann::json::object();
  for (const auto& [family, list] : ByFamily(runs))
    j["families"][family] = Figures(list);
  j["pooled"] = Figures(Pooled(runs));
  j["failures"] = nlohmann::json::array();
  j["runs"] = nlohmann::json::array();
  for (const GraspSweepRun& r : runs) {
    const std::string cls(ToString(ClassifyRun(r.run)));
    nlohmann::json s = r.run.summary;
    s["family"] = r.family;
    s["scene_seed"] = r.scene_seed;
    s["class"] = cls;
    s["target_in_view_at_start"] = r.target_in_view;
    j["runs"].push_back(std::move(s));
    if (AsPromised(r)) continue;
    j["failures"].push_back({{"family", r.family},
                             {"scene", r.scene_file},
                             {"scene_seed", r.scene_seed},
                             {"seed", r.run.seed},
                             {"class", cls},
                             {"outcome", r.run.outcome},
                             {"rerun", Rerun(r)}});
    if (!r.recording.empty()) j["failures"].back()["recording"] = r.recording;
  }
  return j;
}

std::string GraspSweepText(const std::vector<GraspSweepRun>& runs) {
  std::string out = fmt::format("grasp sweep: {} runs\n", runs.size());
  out += fmt::format("  {:<18}{:>9}{:>11}{:>16}{:>9}{:>13}{:>16}{:>11}  {}\n", "family", "runs",
                     "promised", "error med/max", "< 5 mm", "shift max", "plan med/p95",
                     "recovered", "failures");
  const auto row = [&out](const std::string& name, const nlohmann::json& f) {
    const auto pair = [&f](const char* key, const char* a, const char* b) {
      const nlohmann::json& s = f[key];
      if (s.is_null()) return std::string("-");
      return fmt::format("{:.2f}/{:.2f}", s[a].get<double>(), s[b].get<double>());
    };
    const auto pct = [&f](const char* key) {
      return f[key].is_null() ? std::string("-")
                              : fmt::format("{:.0f} %", 100.0 * f[key].get<double>());
    };
    std::string classes;
    for (const auto& [c, n] : f["classes"].items())
      classes += fmt::format("{}{} {}", classes.empty() ? "" : ", ", c, n.get<int>());
    const nlohmann::json& shift = f["shift_mm"];
    out += fmt::format(
        "  {:<18}{:>9}{:>11}{:>16}{:>9}{:>13}{:>16}{:>11}  {}\n", name, f["runs"].get<int>(),
        fmt::format("{}", f["as_promised"].get<int>()), pair("error_mm", "median", "max"),
        pct("below_5mm"),
        shift.is_null() ? std::string("-") : fmt::format("{:.1f} mm", shift["max"].get<double>()),
        pair("plan_ms", "median", "p95"),
        fmt::format("{}/{}", f["recovered"].get<int>(), f["recovering"].get<int>()),
        classes.empty() ? "-" : classes);
  };
  const nlohmann::json j = GraspSweepJson(runs);
  for (const auto& [family, f] : j["families"].items())
    row(family, f);
  row("pooled (lifts)", j["pooled"]);
  for (const nlohmann::json& f : j["failures"])
    out += fmt::format("  FAILED {} [{}] {}: {}\n    rerun: {}\n", f["family"].get<std::string>(),
                       f["class"].get<std::string>(), f["scene"].get<std::string>(),
                       f["outcome"].get<std::string>(), f["rerun"].get<std::string>());
  return out;
}

Figure GraspSweepFigure(const std::vector<GraspSweepRun>& runs) {
  using report::Panel;
  using report::Series;
  using report::SeriesKind;
  constexpr const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                     "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  const auto families = ByFamily(runs);
  Figure fig;
  fig.title = fmt::format("ambidex bench grasp: {} runs", runs.size());
  fig.columns = 2;
  Panel rate{"runs as promised per family (x: family, in name order)", "family", "rate", {}};
  Panel error{"final true TCP error of each lift", "run", "error [mm]", {}};
  Panel shift{"target shift before the close, each lift", "run", "shift [mm]", {}};
  Panel classes{"failures per class and family", "family", "runs", {}};
  Series& r = rate.Add({"rate", SeriesKind::kPoints, {}, kColors[0], false, 4.0});
  Series& e = error.Add({"error", SeriesKind::kPoints, {}, kColors[0], false, 2.5});
  Series& s = shift.Add({"shift", SeriesKind::kPoints, {}, kColors[1], false, 2.5});
  std::map<std::string, Series> by_class;
  int fi = 0, run_index = 0;
  for (const auto& [family, list] : families) {
    int promised = 0;
    std::map<std::string, int> counts;
    for (const GraspSweepRun* g : list) {
      promised += AsPromised(*g) ? 1 : 0;
      ++run_index;
      if (!AsPromised(*g)) ++counts[std::string(ToString(ClassifyRun(g->run)))];
      if (!g->run.lifted) continue;
      e.points.push_back({static_cast<double>(run_index), g->run.final_tcp_error_mm});
      s.points.push_back(
          {static_cast<double>(run_index), Number(g->run.summary, "object_shift_mm")});
    }
    r.points.push_back({static_cast<double>(fi), static_cast<double>(promised) / list.size()});
    for (const auto& [c, n] : counts) {
      auto it = by_class.find(c);
      if (it == by_class.end()) {
        const char* color = kColors[(by_class.size() + 2) % std::size(kColors)];
        it = by_class.emplace(c, Series{c, SeriesKind::kPoints, {}, color, false, 4.0}).first;
      }
      it->second.points.push_back({static_cast<double>(fi), static_cast<double>(n)});
    }
    ++fi;
  }
  rate.Add({"target 97 %", SeriesKind::kHLine, {{0, 0.97}}, kColors[3], true, 1.0});
  error.Add({"5 mm", SeriesKind::kHLine, {{0, 5.0}}, kColors[3], true, 1.0});
  shift.Add({"5 mm", SeriesKind::kHLine, {{0, 5.0}}, kColors[3], true, 1.0});
  for (auto& [c, series] : by_class)
    classes.Add(std::move(series));
  fig.panels = {std::move(rate), std::move(error), std::move(shift), std::move(classes)};
  return fig;
}

}  // namespace ambidex::bench
