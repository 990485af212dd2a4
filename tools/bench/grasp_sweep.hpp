#pragma once
/// @file
/// The figures of `ambidex bench grasp`: the demo run over many generated scenes (families of
/// tools/scene_generator), each run's failure put in a class, and per family and pooled the
/// success rate, the final TCP error, how far the target was pushed, the planning time and the
/// failure counts; as text, JSON and an SVG summary.
///
/// Why separate from the command: the classes and the figures are tested on hand-made runs,
/// without a simulation.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/report/demo_sweep.hpp"
#include "tools/report/svg_plot.hpp"

namespace ambidex::bench {

using report::Figure;
using report::SweepRun;

/// Why a run did not lift its target (kNone: it did).
enum class FailureClass {
  kNone,
  kNoIk,           ///< plan failed: no_ik_solution
  kTimeout,        ///< the planner or a task phase ran out of time
  kStall,          ///< the approach stalled (a joint blocked short of its goal)
  kCollisionStop,  ///< the reactive layer stopped the arm on a collision force
  kMarkerLost,     ///< the hand marker was out of view when the hand closed and it missed
  kObjectPushed,   ///< the open hand pushed the target away (more than kPushedMm)
  kTargetNotSeen,  ///< the head never saw the target
  kGraspMissed,    ///< the hand closed on nothing else
  kLiftFailed,     ///< no lift path, or the object dropped
  kOther,
};
inline constexpr int kFailureClasses = 11;

/// A target moved more than this before the close counts as pushed [mm].
inline constexpr double kPushedMm = 20.0;

/// "none", "no_ik", "timeout", "stall", "collision_stop", "marker_lost", "object_pushed",
/// "target_not_seen", "grasp_missed", "lift_failed", "other".
std::string_view ToString(FailureClass c);

/// The class of a run from its task message and summary (object_shift_mm,
/// marker_visible_at_close).
FailureClass ClassifyRun(const SweepRun& run);

/// One run of the sweep: a generated scene and a demo seed.
struct GraspSweepRun {
  std::string family;
  std::string scene_file;
  std::uint64_t scene_seed = 0;
  bool target_in_view = true;   ///< the start head pose saw the target
  bool expect_failure = false;  ///< the family promises no grasp (unreachable)
  std::string recording;        ///< the run's MCAP file, kept when it failed (or "")
  SweepRun run;
};

/// Whether a run did what its family promises: lifted, or for expect_failure a no_ik failure.
bool AsPromised(const GraspSweepRun& r);

/// {"families": {name: figures}, "pooled": figures (families that expect a lift),
///  "failures": [{"family", "scene", "scene_seed", "seed", "class", "outcome", "rerun",
///                "recording" (with --record-failures)}],
///  "runs": [per-run summary objects with family, scene and class]}; figures are
/// {"runs", "as_promised", "rate", "lifted", "error_mm": {median, p95, max}, "below_5mm",
///  "shift_mm": {median, p95, max}, "shift_below_5mm", "max_shift_without_stop_mm",
///  "plan_ms": {median, p95, max} (planning + smoothing), "classes": {class: count}}.
nlohmann::json GraspSweepJson(const std::vector<GraspSweepRun>& runs);

/// A table per family and pooled, then one line per failure with the command that reruns it.
std::string GraspSweepText(const std::vector<GraspSweepRun>& runs);

/// Panels: the rate per family, the final TCP error per run, the target's shift per run, and the
/// failure classes per family.
Figure GraspSweepFigure(const std::vector<GraspSweepRun>& runs);

}  // namespace ambidex::bench
