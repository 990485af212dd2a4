#include "tools/report/demo_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::report {

namespace {

constexpr int kExecSucceeded = 3;  // ambidex_msgs_EXEC_SUCCEEDED (framework/msgs/execution.idl)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Forward kinematics of full configurations built from the scene's start plus named values.
class Kinematics {
 public:
  Kinematics(const scene::Scene& scene, const model::KinematicTree& tree)
      : tree_(tree), poses_(static_cast<std::size_t>(tree.num_links())) {
    start_ = tree.NeutralConfiguration();
    for (int d = 0; d < tree.num_dofs(); ++d)
      start_[d] = scene.StartValue(tree.dof_joint(d).name);
  }
  /// Tree dof of each name (-1 when the tree has no such movable joint).
  std::vector<int> Dofs(const std::vector<std::string>& names) const {
    std::vector<int> out;
    out.reserve(names.size());
    for (const std::string& n : names) {
      const int j = tree_.FindJoint(n);
      out.push_back(j >= 0 && tree_.joint(j).movable() ? tree_.DofIndex(n) : -1);
    }
    return out;
  }
  /// Pose in base_link of `link` with the start configuration and `values` at `dofs`.
  Eigen::Isometry3d LinkPose(int link, const std::vector<int>& dofs, const double* values) {
    Eigen::VectorXd q = start_;
    for (std::size_t i = 0; i < dofs.size(); ++i) {
      if (dofs[i] >= 0) q[dofs[i]] = values[i];
    }
    tree_.ForwardKinematics(q, poses_);
    return poses_[static_cast<std::size_t>(link)];
  }

 private:
  const model::KinematicTree& tree_;
  Eigen::VectorXd start_;
  std::vector<Eigen::Isometry3d> poses_;
};

int TcpLink(const DemoRecording& rec, const model::KinematicTree& tree,
            const model::EndEffectorSet& eefs) {
  const model::EndEffector* e = eefs.Find(rec.eef);
  return e == nullptr ? -1 : tree.LinkIndex(e->tcp_link);
}

const scene::Grasp* FindGrasp(const DemoRecording& rec, const scene::Scene& scene) {
  const scene::GraspSet* set = scene.target().GraspsFor(rec.eef);
  if (set == nullptr) return nullptr;
  for (const scene::Grasp& g : set->grasps) {
    if (g.name == rec.grasp) return &g;
  }
  return nullptr;
}

/// Every k-th index so that at most `max` remain (always the last one).
std::vector<std::size_t> Subsample(std::size_t n, std::size_t max) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  const std::size_t step = std::max<std::size_t>(1, (n + max - 1) / max);
  for (std::size_t i = 0; i < n; i += step)
    out.push_back(i);
  if (out.back() != n - 1) out.push_back(n - 1);
  return out;
}

/// Approach statuses (the ones the figures show).
std::vector<const ExecSample*> ApproachSamples(const DemoRecording& rec) {
  std::vector<const ExecSample*> out;
  for (const ExecSample& s : rec.exec) {
    if (s.id == rec.approach_id && s.temporary_goal.size() == rec.exec_names.size())
      out.push_back(&s);
  }
  return out;
}

/// Execution time of request `id`: first status -> first SUCCEEDED (0 if it never succeeded).
double ExecutionSeconds(const DemoRecording& rec, std::uint64_t id) {
  double first = kNaN;
  for (const ExecSample& s : rec.exec) {
    if (s.id != id) continue;
    if (std::isnan(first)) first = s.t;
    if (s.state == kExecSucceeded) return s.t - first;
  }
  return 0.0;
}

/// The first status time of request `id` (-inf without one).
double StartOf(const DemoRecording& rec, std::uint64_t id) {
  for (const ExecSample& s : rec.exec) {
    if (s.id == id) return s.t;
  }
  return -std::numeric_limits<double>::infinity();
}

double FirstExecTime(const DemoRecording& rec) {
  return StartOf(rec, rec.approach_id);
}

/// The start of the first approach (before any recovery).
double FirstApproachTime(const DemoRecording& rec) {
  return StartOf(rec, rec.first_approach_id != 0 ? rec.first_approach_id : rec.approach_id);
}

/// {"attempt", "cause", "status"} per recovery status ("recovery k of n: <cause> of ...").
nlohmann::json RecoveriesJson(const std::vector<std::string>& statuses) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < statuses.size(); ++i) {
    const std::string& s = statuses[i];
    const std::size_t colon = s.find(": ");
    const std::size_t end = colon == std::string::npos ? colon : s.find(' ', colon + 2);
    const std::string cause =
        colon == std::string::npos ? "" : s.substr(colon + 2, end - (colon + 2));
    out.push_back({{"attempt", i + 1}, {"cause", cause}, {"status", s}});
  }
  return out;
}

std::string Slug(double v) {
  return fmt::format("{:g}", v);
}

/// True TCP-to-grasp distance [mm] over time, from the approach's start until the hand closed.
std::vector<Point> TcpToGraspSeries(const DemoRecording& rec, const scene::Scene& scene,
                                    const model::KinematicTree& tree,
                                    const model::EndEffectorSet& eefs, std::size_t max_points) {
  std::vector<Point> out;
  const int tcp = TcpLink(rec, tree, eefs);
  const scene::Grasp* grasp = FindGrasp(rec, scene);
  if (tcp < 0 || grasp == nullptr || rec.target.empty()) return out;
  Kinematics k(scene, tree);
  const std::vector<int> dofs = k.Dofs(rec.truth_names);
  const double t0 = FirstExecTime(rec);
  const double t1 =
      rec.close_time >= 0.0 ? rec.close_time : std::numeric_limits<double>::infinity();
  std::vector<const JointSample*> samples;
  for (const JointSample& s : rec.truth) {
    if (s.t >= t0 && s.t <= t1 && s.position.size() == rec.truth_names.size())
      samples.push_back(&s);
  }
  std::size_t obj = 0;
  for (std::size_t i : Subsample(samples.size(), max_points)) {
    const JointSample& s = *samples[i];
    while (obj + 1 < rec.target.size() && rec.target[obj + 1].t <= s.t)
      ++obj;
    const Eigen::Vector3d tcp_w =
        (scene.robot_pose * k.LinkPose(tcp, dofs, s.position.data())).translation();
    const Eigen::Vector3d g = (rec.target[obj].pose * grasp->tcp_in_object).translation();
    out.push_back({s.t, 1e3 * (tcp_w - g).norm()});
  }
  return out;
}

}  // namespace

DemoAnalysis Analyze(const DemoRecording& rec, const scene::Scene& scene,
                     const model::KinematicTree& tree, const model::EndEffectorSet& eefs) {
  DemoAnalysis a;
  if (rec.target.size() >= 2) {
    a.object_rise_m =
        rec.target.back().pose.translation().z() - rec.target.front().pose.translation().z();
  }
  a.object_lifted = a.object_rise_m >= kLiftedThreshold;
  a.success = rec.task_state == "succeeded" && a.object_lifted;
  a.approach_s = ExecutionSeconds(rec, rec.approach_id);
  a.lift_s = rec.lift_id != 0 ? ExecutionSeconds(rec, rec.lift_id) : 0.0;

  a.final_tcp_error_mm = kNaN;
  a.object_shift_mm = kNaN;
  a.final_tcp_error_start_object_mm = kNaN;
  const int tcp = TcpLink(rec, tree, eefs);
  const scene::Grasp* grasp = FindGrasp(rec, scene);
  if (rec.close_time >= 0.0 && tcp >= 0 && grasp != nullptr &&
      rec.close_truth.position.size() == rec.truth_names.size()) {
    Kinematics k(scene, tree);
    const Eigen::Isometry3d tcp_world =
        scene.robot_pose *
        k.LinkPose(tcp, k.Dofs(rec.truth_names), rec.close_truth.position.data());
    const Eigen::Isometry3d grasp_world = rec.close_target * grasp->tcp_in_object;
    a.final_tcp_error_mm = 1e3 * (tcp_world.translation() - grasp_world.translation()).norm();
    const Eigen::Vector3d in_grasp = 1e3 * (grasp_world.linear().transpose() *
                                            (tcp_world.translation() - grasp_world.translation()));
    for (int i = 0; i < 3; ++i)
      a.final_tcp_error_in_grasp_mm[static_cast<std::size_t>(i)] = in_grasp[i];
    // The target where it stood when the first approach started (the latest sample not after).
    const double t0 = FirstApproachTime(rec);
    const ObjectSample* start = rec.target.empty() ? nullptr : &rec.target.front();
    for (const ObjectSample& s : rec.target)
      if (s.t <= t0) start = &s;
    if (start != nullptr) {
      a.object_shift_mm = 1e3 * (rec.close_target.translation() - start->pose.translation()).norm();
      a.final_tcp_error_start_object_mm =
          1e3 *
          (tcp_world.translation() - (start->pose * grasp->tcp_in_object).translation()).norm();
    }
  }

  a.marker_visible_end_fraction = kNaN;
  if (rec.close_time >= 0.0) {
    const MarkerFrame* last = nullptr;
    int in_window = 0, visible = 0;
    for (const MarkerFrame& f : rec.markers) {
      if (f.eef != rec.eef || f.t > rec.close_time) continue;
      last = &f;
      if (f.t >= rec.close_time - kMarkerEndWindowS) {
        ++in_window;
        visible += f.visible ? 1 : 0;
      }
    }
    a.marker_visible_at_close = last != nullptr && last->visible;
    if (in_window > 0) a.marker_visible_end_fraction = static_cast<double>(visible) / in_window;
  }

  const double t0 = FirstApproachTime(rec);
  const std::vector<int> truth_dofs = Kinematics(scene, tree).Dofs(rec.truth_names);
  for (const std::string& j : rec.plan_joints) {
    const int dof = tree.FindJoint(j) >= 0 ? tree.DofIndex(j) : -1;
    if (dof < 0) continue;
    const auto it = std::find(truth_dofs.begin(), truth_dofs.end(), dof);
    if (it == truth_dofs.end()) continue;
    const auto col = static_cast<std::size_t>(it - truth_dofs.begin());
    const double limit = tree.velocity_limits()[dof];
    for (const JointSample& s : rec.truth) {
      if (s.t < t0 || col >= s.velocity.size() || limit <= 0.0) continue;
      a.max_velocity_ratio = std::max(a.max_velocity_ratio, std::abs(s.velocity[col]) / limit);
    }
  }
  for (const ExecSample* s : ApproachSamples(rec)) {
    const Eigen::Vector3d e(s->visual_error[0], s->visual_error[1], s->visual_error[2]);
    a.max_visual_error_mm = std::max(a.max_visual_error_mm, 1e3 * e.norm());
  }
  a.min_tcp_to_grasp_mm = kNaN;
  for (const Point& p : TcpToGraspSeries(rec, scene, tree, eefs, 1u << 30))
    a.min_tcp_to_grasp_mm =
        std::isnan(a.min_tcp_to_grasp_mm) ? p.y : std::min(a.min_tcp_to_grasp_mm, p.y);
  return a;
}

nlohmann::json SummaryJson(const DemoRecording& rec, const DemoAnalysis& a) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j;
  j["success"] = a.success;
  j["eef"] = rec.eef;
  j["grasp"] = rec.grasp;
  j["planning_ms"] = rec.planning_ms;
  j["execution_s"] = a.approach_s;
  j["final_tcp_error_mm"] = number(a.final_tcp_error_mm);
  j["object_lifted"] = a.object_lifted;
  j["seed"] = rec.seed;
  // Beyond the contract's first eight fields (docs/json-outputs.md):
  j["scene"] = rec.scene_file;
  j["visual_correction"] = rec.visual_correction;
  j["smoothing_ms"] = rec.smoothing_ms;
  j["plan_total_ms"] = rec.plan_total_ms;
  j["lift_s"] = a.lift_s;
  j["object_rise_m"] = a.object_rise_m;
  j["max_velocity_ratio"] = a.max_velocity_ratio;
  j["max_visual_error_mm"] = a.max_visual_error_mm;
  j["min_tcp_to_grasp_mm"] = number(a.min_tcp_to_grasp_mm);
  j["object_shift_mm"] = number(a.object_shift_mm);
  j["final_tcp_error_start_object_mm"] = number(a.final_tcp_error_start_object_mm);
  if (std::isfinite(a.final_tcp_error_mm))
    j["final_tcp_error_in_grasp_mm"] = a.final_tcp_error_in_grasp_mm;
  j["marker_visible_at_close"] = a.marker_visible_at_close;
  j["marker_visible_end_fraction"] = number(a.marker_visible_end_fraction);
  j["task_state"] = rec.task_state;
  j["task_message"] = rec.task_message;
  j["retries"] = rec.retries;
  if (!rec.faults.empty()) j["faults"] = rec.faults;
  j["recoveries"] = RecoveriesJson(rec.recoveries);
  if (rec.plan_received && !rec.plan_success) j["plan_reason"] = rec.plan_reason;
  j["wall_s"] = rec.wall_s;
  return j;
}

Figure WorkspaceFigure(const DemoRecording& rec, const scene::Scene& scene,
                       const model::KinematicTree& tree, const model::EndEffectorSet& eefs) {
  Figure f;
  f.title = fmt::format("TCP in base_link: {} hand, grasp {}{}", rec.eef, rec.grasp,
                        rec.visual_correction ? ", visual correction" : ", no visual correction");
  f.columns = 2;
  Panel top{"top view", "x [m]", "y [m]", {}, true, true};
  Panel side{"side view", "x [m]", "z [m]", {}, true, true};
  const int tcp = TcpLink(rec, tree, eefs);
  if (tcp < 0) {
    f.panels = {top, side};
    return f;
  }
  Kinematics k(scene, tree);
  std::vector<Eigen::Vector3d> planned, goals, executed;
  // The planned path, 10 points per straight C-space segment.
  const std::size_t n = rec.plan_joints.size();
  if (n > 0 && rec.plan_waypoints.size() >= n) {
    const std::vector<int> dofs = k.Dofs(rec.plan_joints);
    const std::size_t count = rec.plan_waypoints.size() / n;
    std::vector<double> q(n);
    for (std::size_t w = 0; w + 1 < count || (count == 1 && w == 0); ++w) {
      const int steps = count == 1 ? 1 : 10;
      for (int s = 0; s < steps; ++s) {
        const double t = static_cast<double>(s) / steps;
        for (std::size_t j = 0; j < n; ++j) {
          const double a = rec.plan_waypoints[w * n + j];
          const double b = count == 1 ? a : rec.plan_waypoints[(w + 1) * n + j];
          q[j] = a + t * (b - a);
        }
        planned.push_back(k.LinkPose(tcp, dofs, q.data()).translation());
      }
      if (count == 1) break;
    }
    if (count > 1) {
      planned.push_back(k.LinkPose(tcp, dofs, &rec.plan_waypoints[(count - 1) * n]).translation());
    }
  }
  // Temporary goals and the visual correction's displacement vectors.
  const std::vector<const ExecSample*> approach = ApproachSamples(rec);
  const std::vector<int> exec_dofs = k.Dofs(rec.exec_names);
  for (std::size_t i : Subsample(approach.size(), 150))
    goals.push_back(k.LinkPose(tcp, exec_dofs, approach[i]->temporary_goal.data()).translation());
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> arrows;
  double max_e = 0.0;
  for (std::size_t i : Subsample(approach.size(), 30)) {
    const ExecSample& s = *approach[i];
    const Eigen::Vector3d e(s.visual_error[0], s.visual_error[1], s.visual_error[2]);
    if (!s.visual_correction_active || !e.allFinite()) continue;
    arrows.emplace_back(k.LinkPose(tcp, exec_dofs, s.temporary_goal.data()).translation(), e);
    max_e = std::max(max_e, e.norm());
  }
  // The executed path in the true world, expressed in the true base_link.
  const std::vector<int> truth_dofs = k.Dofs(rec.truth_names);
  const double t0 = FirstExecTime(rec);
  std::vector<const JointSample*> truth;
  for (const JointSample& s : rec.truth) {
    if (s.t >= t0 && s.position.size() == rec.truth_names.size()) truth.push_back(&s);
  }
  for (std::size_t i : Subsample(truth.size(), 600))
    executed.push_back(k.LinkPose(tcp, truth_dofs, truth[i]->position.data()).translation());

  // Arrow scale: the longest displacement drawn as a tenth of the planned path's extent.
  double extent = 0.0;
  for (const auto& p : planned)
    extent = std::max(extent, (p - planned.front()).norm());
  double scale = 1.0;
  if (max_e > 1e-9 && extent > 0.0) scale = std::max(1.0, std::round(0.1 * extent / max_e));

  auto add = [](Panel& panel, const std::string& name, SeriesKind kind,
                const std::vector<Eigen::Vector3d>& pts, int ax, int ay, const char* color,
                bool dashed, double width) {
    Series s{name, kind, {}, color, dashed, width};
    for (const auto& p : pts)
      s.points.push_back({p[ax], p[ay]});
    panel.Add(std::move(s));
  };
  for (auto [panel, ay] : {std::pair<Panel*, int>{&top, 1}, std::pair<Panel*, int>{&side, 2}}) {
    add(*panel, "planned TCP path", SeriesKind::kLine, planned, 0, ay, "#1f77b4", true, 1.8);
    add(*panel, "temporary goals", SeriesKind::kPoints, goals, 0, ay, "#ff7f0e", false, 1.8);
    add(*panel, "executed TCP path (true)", SeriesKind::kLine, executed, 0, ay, "#2ca02c", false,
        1.6);
    Series vc{fmt::format("visual correction e (x{})", Slug(scale)),
              SeriesKind::kArrows,
              {},
              "#d62728",
              false,
              1.2};
    for (const auto& [from, e] : arrows) {
      vc.points.push_back({from[0], from[ay]});
      vc.points.push_back({from[0] + scale * e[0], from[ay] + scale * e[ay]});
    }
    panel->Add(std::move(vc));
    const scene::Grasp* grasp = FindGrasp(rec, scene);
    if (grasp != nullptr && rec.close_time >= 0.0) {
      const Eigen::Vector3d g =
          (scene.robot_pose.inverse() * rec.close_target * grasp->tcp_in_object).translation();
      add(*panel, "grasp (true)", SeriesKind::kPoints, {g}, 0, ay, "#000000", false, 4.0);
    }
  }
  f.panels = {top, side};
  return f;
}

Figure JointVelocityFigure(const DemoRecording& rec, const model::KinematicTree& tree) {
  Figure f;
  f.title = fmt::format("true joint velocities of the {} chain and their limits", rec.eef);
  f.columns = 2;
  f.panel_height = 220;
  f.panel_width = 460;
  const double t0 = FirstExecTime(rec);
  for (const std::string& joint : rec.plan_joints) {
    const auto it = std::find(rec.truth_names.begin(), rec.truth_names.end(), joint);
    if (it == rec.truth_names.end() || tree.FindJoint(joint) < 0) continue;
    const auto col = static_cast<std::size_t>(it - rec.truth_names.begin());
    const double limit = tree.velocity_limits()[tree.DofIndex(joint)];
    Panel p{joint, "simulation time [s]", "velocity [rad/s]", {}, false, false};
    Series v{"velocity", SeriesKind::kLine, {}, "#1f77b4", false, 1.2};
    std::vector<const JointSample*> samples;
    for (const JointSample& s : rec.truth) {
      if (s.t >= t0 && col < s.velocity.size()) samples.push_back(&s);
    }
    for (std::size_t i : Subsample(samples.size(), 800))
      v.points.push_back({samples[i]->t, samples[i]->velocity[col]});
    p.Add(std::move(v));
    p.Add({"+limit", SeriesKind::kHLine, {{0.0, limit}}, "#d62728", true, 1.0});
    p.Add({"-limit", SeriesKind::kHLine, {{0.0, -limit}}, "#d62728", true, 1.0});
    f.panels.push_back(std::move(p));
  }
  if (f.panels.empty()) f.panels.push_back({"no executed chain", "", "", {}, false, false});
  return f;
}

Figure ErrorFigure(const DemoRecording& rec, const scene::Scene& scene,
                   const model::KinematicTree& tree, const model::EndEffectorSet& eefs) {
  Figure f;
  f.title = "errors during the approach";
  f.columns = 1;
  f.panel_height = 300;
  f.panel_width = 760;
  Panel p{"", "simulation time [s]", "[mm]", {}, false, true};
  Series e{"visual error |e|", SeriesKind::kLine, {}, "#d62728", false, 1.4};
  for (const ExecSample* s : ApproachSamples(rec)) {
    const Eigen::Vector3d v(s->visual_error[0], s->visual_error[1], s->visual_error[2]);
    e.points.push_back({s->t, 1e3 * v.norm()});
  }
  p.Add(std::move(e));
  Series d{"true TCP to grasp distance",
           SeriesKind::kLine,
           TcpToGraspSeries(rec, scene, tree, eefs, 600),
           "#2ca02c",
           false,
           1.4};
  p.Add(std::move(d));
  f.panels.push_back(std::move(p));
  return f;
}

std::vector<std::string> WriteReport(const std::string& dir, const DemoRecording& rec,
                                     const DemoAnalysis& analysis, const scene::Scene& scene,
                                     const model::KinematicTree& tree,
                                     const model::EndEffectorSet& eefs) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create the report folder '{}': {}", dir, ec.message()));
  const std::filesystem::path d(dir);
  std::vector<std::string> files;
  auto svg = [&](const Figure& f, const char* name) {
    const std::string path = (d / name).string();
    WriteSvg(f, path);
    files.push_back(path);
  };
  svg(WorkspaceFigure(rec, scene, tree, eefs), "workspace.svg");
  svg(JointVelocityFigure(rec, tree), "joint_velocities.svg");
  svg(ErrorFigure(rec, scene, tree, eefs), "errors.svg");
  const std::string json_path = (d / "summary.json").string();
  std::ofstream out(json_path, std::ios::trunc);
  out << SummaryJson(rec, analysis).dump(2) << "\n";
  if (!out) throw Error(fmt::format("cannot write '{}'", json_path));
  files.push_back(json_path);
  return files;
}

}  // namespace ambidex::report
