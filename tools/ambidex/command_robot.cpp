/// `ambidex robot fk URDF --link NAME [--joint NAME=VALUE ...] [--platform] [--eef FILE] [--json]`:
/// the pose of one link in the root frame (JSON {"link", "xyz", "rpy", "matrix"}; matrix 4x4
/// row-major).
/// `ambidex robot info URDF [--eef FILE] [--platform] [--json]`: chains, joints and limits. The
/// chains come from the end-effector file (default: URDF's name with .eef.yaml, if it exists);
/// without one, the chains from the root to every leaf with movable joints are listed.
/// `--platform` adds the holonomic base the end-effector file declares (`platform:`,
/// framework/robotics/model/planar_base.hpp) above the root: its joints come first, and poses
/// are in its parent frame (odom).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/model/planar_base.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/number_option.hpp"

namespace ambidex::tools {
namespace {

/// The robot files of a command: the URDF, its end-effector file and whether the base moves.
struct RobotFiles {
  std::string urdf;
  std::string eef;  ///< "": the URDF's name with .eef.yaml, when that exists
  bool platform = false;

  std::string EefPath() const {
    if (!eef.empty()) return eef;
    std::filesystem::path p(urdf);
    p.replace_extension(".eef.yaml");
    return std::filesystem::exists(p) ? p.string() : "";
  }
  /// The tree, with the end-effector file's planar base above its root when `platform`.
  /// @throws InputError when --platform has no end-effector file or it declares no platform.
  model::KinematicTree Tree() const {
    if (!platform) return model::KinematicTree::FromUrdfFile(urdf);
    const std::string path = EefPath();
    if (path.empty())
      throw InputError(fmt::format("--platform: no end-effector file beside {} (--eef)", urdf));
    const std::optional<model::PlanarBase> base = model::ReadPlanarBase(path);
    if (!base) throw InputError(fmt::format("--platform: {} declares no platform", path));
    return model::LoadWithPlanarBase(urdf, *base);
  }
};

void AddRobotFiles(CLI::App* cmd, RobotFiles& files) {
  cmd->add_option("urdf", files.urdf, "URDF file")->required();
  cmd->add_option("--eef", files.eef,
                  "end-effector file (default: the URDF's name with .eef.yaml, if present)");
  cmd->add_flag("--platform", files.platform,
                "add the holonomic base the end-effector file declares (`platform:`)");
}

struct FkOptions {
  RobotFiles robot;
  std::string link;
  std::vector<std::string> joints;
  bool json = false;
};

struct InfoOptions {
  RobotFiles robot;
  bool json = false;
};

/// URDF rpy (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Vector3d Rpy(const Eigen::Matrix3d& r) {
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  if (std::abs(std::cos(pitch)) < 1e-9) return {0.0, pitch, std::atan2(-r(0, 1), r(1, 1))};
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

double Clean(double v) {
  return std::abs(v) < 1e-12 ? 0.0 : v;
}

int RunFk(const FkOptions& o) {
  const auto tree = o.robot.Tree();
  const int link = tree.FindLink(o.link);
  if (link < 0) {
    throw InputError(fmt::format("--link: unknown link '{}' in {}", o.link, o.robot.urdf));
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(tree.num_dofs());
  for (const std::string& assignment : o.joints) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError(fmt::format("--joint '{}': expected NAME=VALUE", assignment));
    }
    const std::string name = assignment.substr(0, eq);
    const std::string text = assignment.substr(eq + 1);
    const int j = tree.FindJoint(name);
    if (j < 0)
      throw InputError(fmt::format("--joint: unknown joint '{}' in {}", name, o.robot.urdf));
    if (!tree.joint(j).movable()) {
      throw InputError(fmt::format("--joint: joint '{}' is fixed", name));
    }
    std::string why;
    const std::optional<double> parsed = ParseNumber(text, NumberRange<double>{}, why);
    if (!parsed) throw InputError(fmt::format("--joint {}: {}", name, why));
    const double value = *parsed;
    const auto& lim = tree.joint(j).limits;
    if (value < lim.lower || value > lim.upper) {
      spdlog::warn("joint {} = {} is outside its limits [{}, {}]", name, value, lim.lower,
                   lim.upper);
    }
    q[tree.joint(j).dof] = value;
  }
  std::vector<Eigen::Isometry3d> poses(tree.num_links());
  tree.ForwardKinematics(q, poses);
  const Eigen::Isometry3d& t = poses[link];
  const Eigen::Vector3d xyz = t.translation();
  const Eigen::Vector3d rpy = Rpy(t.linear());
  if (o.json) {
    nlohmann::ordered_json matrix = nlohmann::ordered_json::array();
    for (int r = 0; r < 4; ++r) {
      nlohmann::ordered_json row = nlohmann::ordered_json::array();
      for (int c = 0; c < 4; ++c)
        row.push_back(Clean(t.matrix()(r, c)));
      matrix.push_back(row);
    }
    const nlohmann::ordered_json out = {{"link", o.link},
                                        {"xyz", {Clean(xyz.x()), Clean(xyz.y()), Clean(xyz.z())}},
                                        {"rpy", {Clean(rpy.x()), Clean(rpy.y()), Clean(rpy.z())}},
                                        {"matrix", matrix}};
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("link %s in %s\n", o.link.c_str(), tree.link(0).name.c_str());
    std::printf("xyz  %.6f %.6f %.6f\n", Clean(xyz.x()), Clean(xyz.y()), Clean(xyz.z()));
    std::printf("rpy  %.6f %.6f %.6f\n", Clean(rpy.x()), Clean(rpy.y()), Clean(rpy.z()));
    for (int r = 0; r < 4; ++r) {
      std::printf("%s%10.6f %10.6f %10.6f %10.6f\n", r == 0 ? "matrix " : "       ",
                  Clean(t.matrix()(r, 0)), Clean(t.matrix()(r, 1)), Clean(t.matrix()(r, 2)),
                  Clean(t.matrix()(r, 3)));
    }
  }
  return kExitOk;
}

const char* TypeName(model::JointType t) {
  switch (t) {
    case model::JointType::kRevolute:
      return "revolute";
    case model::JointType::kContinuous:
      return "continuous";
    case model::JointType::kPrismatic:
      return "prismatic";
    case model::JointType::kFixed:
      return "fixed";
  }
  return "?";
}

int RunInfo(const InfoOptions& o) {
  const auto tree = o.robot.Tree();
  const std::string eef_path = o.robot.EefPath();
  struct ChainInfo {
    std::string name;
    std::string tip;
    std::vector<std::string> joints;
    std::vector<std::string> prefix;
  };
  std::vector<ChainInfo> chains;
  std::optional<model::PlanarBase> platform;
  if (!eef_path.empty()) {
    const auto set = model::EndEffectorSet::Load(eef_path, tree);
    for (const auto& e : set.end_effectors()) {
      chains.push_back({e.name, e.tcp_link, e.chain, e.prefix_joints});
    }
    platform = set.platform();
  } else {
    for (int l = 1; l < tree.num_links(); ++l) {
      if (!tree.link(l).child_links.empty()) continue;
      const auto chain = model::Chain::FromLinks(tree, tree.link(0).name, tree.link(l).name);
      if (chain.size() > 0)
        chains.push_back({tree.link(l).name, tree.link(l).name, chain.joint_names(), {}});
    }
  }
  if (o.json) {
    nlohmann::ordered_json out;
    out["robot"] = tree.name();
    out["root"] = tree.link(0).name;
    out["links"] = tree.num_links();
    out["dofs"] = tree.num_dofs();
    if (!eef_path.empty()) out["end_effectors_file"] = eef_path;
    if (platform) {
      const auto joints = platform->joints();
      out["platform"] = {{"parent_frame", platform->parent_frame},
                         {"joints", std::vector<std::string>(joints.begin(), joints.end())},
                         {"in_tree", o.robot.platform}};
    }
    nlohmann::ordered_json cj = nlohmann::ordered_json::array();
    for (const auto& c : chains) {
      cj.push_back(
          {{"name", c.name}, {"tip", c.tip}, {"joints", c.joints}, {"prefix_joints", c.prefix}});
    }
    out["chains"] = cj;
    nlohmann::ordered_json jj = nlohmann::ordered_json::array();
    for (const auto& j : tree.joints()) {
      nlohmann::ordered_json e = {{"name", j.name},
                                  {"type", TypeName(j.type)},
                                  {"parent", tree.link(j.parent_link).name},
                                  {"child", tree.link(j.child_link).name}};
      if (j.movable()) {
        e["dof"] = j.dof;
        e["axis"] = {j.axis.x(), j.axis.y(), j.axis.z()};
        if (std::isfinite(j.limits.lower)) e["lower"] = j.limits.lower;
        if (std::isfinite(j.limits.upper)) e["upper"] = j.limits.upper;
        e["velocity"] = j.limits.velocity;
        e["effort"] = j.limits.effort;
      }
      jj.push_back(e);
    }
    out["joints"] = jj;
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  std::printf("robot %s: %d links, %d joints, %d dofs, root %s\n", tree.name().c_str(),
              tree.num_links(), tree.num_joints(), tree.num_dofs(), tree.link(0).name.c_str());
  if (platform) {
    const auto joints = platform->joints();
    std::printf("platform %s %s %s in %s%s\n", joints[0].c_str(), joints[1].c_str(),
                joints[2].c_str(), platform->parent_frame.c_str(),
                o.robot.platform ? "" : " (not in the tree: --platform)");
  }
  std::printf("\nchains%s:\n", eef_path.empty() ? " (root to each leaf)" : "");
  for (const auto& c : chains) {
    std::string joints;
    for (const auto& j : c.joints)
      joints += " " + j;
    std::printf("  %-12s tip %-12s joints:%s\n", c.name.c_str(), c.tip.c_str(), joints.c_str());
    if (!c.prefix.empty()) {
      std::string prefix;
      for (const auto& j : c.prefix)
        prefix += " " + j;
      std::printf("  %-12s optional prefix:%s\n", "", prefix.c_str());
    }
  }
  std::printf("\n%-20s %-10s %-4s %10s %10s %8s %8s\n", "joint", "type", "dof", "lower", "upper",
              "vel", "effort");
  for (const auto& j : tree.joints()) {
    if (!j.movable()) continue;
    std::printf("%-20s %-10s %-4d %10.4f %10.4f %8.3f %8.1f\n", j.name.c_str(), TypeName(j.type),
                j.dof, j.limits.lower, j.limits.upper, j.limits.velocity, j.limits.effort);
  }
  return kExitOk;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* robot = root.add_subcommand("robot", "Robot model: forward kinematics, chains, limits");
  robot->require_subcommand(1);

  auto fk_options = std::make_shared<FkOptions>();
  CLI::App* fk = robot->add_subcommand("fk", "Pose of a link in the root frame (base_link)");
  AddRobotFiles(fk, fk_options->robot);
  fk->add_option("--link", fk_options->link, "link name")->required();
  fk->add_option("--joint", fk_options->joints, "joint value NAME=VALUE (rad or m); others 0")
      ->take_all();
  fk->add_flag("--json", fk_options->json, "print one JSON object {link, xyz, rpy, matrix}");
  fk->callback([fk_options, &exit_code] { exit_code = RunFk(*fk_options); });

  auto info_options = std::make_shared<InfoOptions>();
  CLI::App* info = robot->add_subcommand("info", "Chains, joints and limits of a URDF");
  AddRobotFiles(info, info_options->robot);
  info->add_flag("--json", info_options->json, "print JSON");
  info->callback([info_options, &exit_code] { exit_code = RunInfo(*info_options); });
}

}  // namespace

AMBIDEX_COMMAND(robot, Setup);

}  // namespace ambidex::tools
