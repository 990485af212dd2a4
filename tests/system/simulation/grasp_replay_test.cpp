// Replays the planner's 20 kitchen grasp approaches (one per grasp, both hands: the paths of
// `ambidex plan scenes/kitchen.yaml --grasp G --seed 1`, stored in kitchen_grasp_paths.json) in
// the ARMAR-III simulator with stiff contact (20 kN/m) and push_objects on: the open hand reaches
// every grasp pose without touching the target or an obstacle, then the close attaches the
// target; the URDF hand (the old contact model) shoves the target on every approach. Joint
// position and velocity limits hold at every step. This is the evidence that push_objects can be
// turned on for the demo together with hand_contact: armar3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "components/simulation/hand_contact.hpp"
#include "components/simulation/simulator.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/unit/simulation/within_limits.hpp"

namespace ambidex::simulation {
namespace {

using testing::WithinLimits;

const std::string kSource = AMBIDEX_SOURCE_DIR;

struct PlannedPath {
  std::string eef, grasp;
  std::vector<std::string> joints;
  std::vector<Eigen::VectorXd> waypoints;
};

std::vector<PlannedPath> LoadPaths() {
  std::ifstream in(kSource + "/tests/system/simulation/kitchen_grasp_paths.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  std::vector<PlannedPath> out;
  for (const nlohmann::json& p : j.at("paths")) {
    PlannedPath path;
    path.eef = p.at("eef");
    path.grasp = p.at("grasp");
    path.joints = p.at("joints").get<std::vector<std::string>>();
    for (const nlohmann::json& w : p.at("path")) {
      const std::vector<double> q = w.get<std::vector<double>>();
      path.waypoints.push_back(Eigen::Map<const Eigen::VectorXd>(q.data(), q.size()));
    }
    out.push_back(std::move(path));
  }
  return out;
}

/// What one replay saw.
struct Replay {
  double peak_contact = 0.0;  ///< [N], over the approach
  double target_moved = 0.0;  ///< [m], at the end of the approach
  double tcp_error = 0.0;     ///< TCP to the grasp pose at the end [m]
  std::string grasped;        ///< what the close attached
  bool limits_ok = true;
};

/// Follows the path at 0.5 rad/s (largest joint) with a velocity feed-forward plus a position
/// correction, holds the end 0.3 s, then closes the hand.
Replay ReplayPath(const scene::Scene& scene, const PlannedPath& path, bool open_hand) {
  SimulatorParams p;
  p.push_objects = true;
  p.contact_stiffness = 2e4;
  p.ft_force_noise_std = 0.0;
  p.ft_torque_noise_std = 0.0;
  if (open_hand) p.hand_contact = Armar3HandContact();
  p.robot_pose = scene.robot_pose;
  Simulator sim(scene.robot.string(), p);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sim.num_joints()));
  for (const scene::JointValue& v : scene.start)
    q0[static_cast<Eigen::Index>(sim.JointIndex(v.joint))] = v.value;
  sim.SetJointPositions(q0);
  for (const scene::Obstacle& o : scene.obstacles)
    sim.AddSceneBody(SceneBody{o.name, o.shape.shape, o.shape.pose, false, 0.0});
  const scene::Object& target = scene.target();
  sim.AddSceneBody(SceneBody{target.name, target.shape.shape, target.shape.pose, true, 0.5});

  std::vector<Eigen::Index> index;
  for (const std::string& j : path.joints)
    index.push_back(static_cast<Eigen::Index>(sim.JointIndex(j)));
  // Reference: straight segments, each at 0.5 rad/s on its largest joint.
  std::vector<double> t_at{0.0};
  for (std::size_t s = 1; s < path.waypoints.size(); ++s) {
    const double d = (path.waypoints[s] - path.waypoints[s - 1]).cwiseAbs().maxCoeff();
    t_at.push_back(t_at.back() + std::max(d / 0.5, 1e-3));
  }
  auto reference = [&](double t) {
    if (t >= t_at.back()) return path.waypoints.back();
    const std::size_t s =
        static_cast<std::size_t>(std::upper_bound(t_at.begin(), t_at.end(), t) - t_at.begin());
    const double a = (t - t_at[s - 1]) / (t_at[s] - t_at[s - 1]);
    return Eigen::VectorXd(path.waypoints[s - 1] + a * (path.waypoints[s] - path.waypoints[s - 1]));
  };
  Replay r;
  constexpr double kDt = 0.01;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(q0.size());
  for (double t = 0.0; t < t_at.back() + 0.3; t += kDt) {
    const Eigen::VectorXd now = reference(t), next = reference(t + kDt);
    const JointState& truth = sim.true_joint_state();
    for (std::size_t k = 0; k < index.size(); ++k) {
      const Eigen::Index i = index[k];
      v[i] = (next[static_cast<Eigen::Index>(k)] - now[static_cast<Eigen::Index>(k)]) / kDt +
             5.0 * (now[static_cast<Eigen::Index>(k)] - truth.position[i]);
    }
    sim.CommandJointVelocities(v);
    sim.Step(kDt);
    r.peak_contact = std::max(r.peak_contact, sim.contact_force());
    if (!WithinLimits(sim)) r.limits_ok = false;
  }
  r.target_moved =
      (sim.SceneBodyPose(target.name).translation() - target.shape.pose.translation()).norm();
  const std::string tcp = path.eef == "left" ? "tcp_left" : "tcp_right";
  const scene::GraspSet* set = target.GraspsFor(path.eef);
  for (const scene::Grasp& g : set->grasps) {
    if (g.name != path.grasp) continue;
    r.tcp_error =
        (sim.TrueLinkPose(tcp).translation() - (target.shape.pose * g.tcp_in_object).translation())
            .norm();
  }
  r.grasped = sim.Grasp(tcp, 0.05);
  return r;
}

TEST(GraspReplayTest, OpenHandReachesEveryKitchenGraspWithoutMovingTheTargetWithPushObjects) {
  const scene::Scene scene = scene::LoadScene(kSource + "/scenes/kitchen.yaml");
  const std::vector<PlannedPath> paths = LoadPaths();
  ASSERT_EQ(paths.size(), 20u);
  for (const PlannedPath& path : paths) {
    SCOPED_TRACE(path.eef + " " + path.grasp);
    const Replay open = ReplayPath(scene, path, true);
    const Replay urdf = ReplayPath(scene, path, false);
    std::printf(
        "%-5s %-18s open hand: peak contact %.2f N, target moved %.1f mm, TCP error %.1f "
        "mm, grasped '%s'; URDF hand: target moved %.1f mm\n",
        path.eef.c_str(), path.grasp.c_str(), open.peak_contact, 1e3 * open.target_moved,
        1e3 * open.tcp_error, open.grasped.c_str(), 1e3 * urdf.target_moved);
    EXPECT_TRUE(open.limits_ok);
    EXPECT_TRUE(urdf.limits_ok);
    EXPECT_EQ(open.peak_contact, 0.0) << "no touch on the approach (target or obstacle)";
    EXPECT_EQ(open.target_moved, 0.0);
    EXPECT_LT(open.tcp_error, 0.01) << "the replay ends at the grasp";
    EXPECT_EQ(open.grasped, scene.target().name);
    EXPECT_GT(urdf.target_moved, 0.01) << "the straight finger box shoves it";
  }
}

}  // namespace
}  // namespace ambidex::simulation
