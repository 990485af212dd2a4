#pragma once
/// @file
/// A seeded generator of paper-like kitchens (Vahrenkamp et al., fig. 3b): ARMAR-III in front of
/// a sideboard with a target object and clutter on it, in five families:
///   open              the target and at most two objects far from it;
///   cluttered         four to six objects close around the target;
///   one_side_blocked  a panel beside the target blocks one hand: only the other can grasp;
///   narrow            clutter and panels leave exactly one reachable grasp;
///   unreachable       the target stands beyond the reach of either arm, hip included;
///   far               an open kitchen moved 0.7 to 1.4 m further ahead and up to 0.4 m aside,
///                     with `platform: free`: no grasp is in reach from the start, and some are
///                     from the base driven to where the kitchen was drawn (paper, section III).
/// The generator draws the sideboard's height (0.8-1.0 m), depth and distance, the target's
/// shape, size, place and yaw, the clutter, the panels, a start posture of the arms and a head
/// pose (most look at the sideboard, some do not see it), gives the target grasps by the rule of
/// grasp_rules.hpp, and keeps a draw only when the family's promise holds (KitchenChecker): the
/// start is collision-free, and the reachable grasps (a collision-free IK solution) are as the
/// family says. Same seed and family, same scene.
///
/// Why here and not in the scene library: checking a promise needs the robot, IK and the
/// collision checker, so the generator sits above the planning library.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "framework/robotics/scene/scene.hpp"

namespace ambidex::scenegen {

enum class Family { kOpen, kCluttered, kOneSideBlocked, kNarrow, kUnreachable, kFar };

/// Every family, in the order above.
inline constexpr Family kFamilies[] = {Family::kOpen,           Family::kCluttered,
                                       Family::kOneSideBlocked, Family::kNarrow,
                                       Family::kUnreachable,    Family::kFar};
/// The families `ambidex bench grasp` runs by default: all but far, whose grasps need a platform
/// that the execution does not drive yet.
inline constexpr Family kSweepFamilies[] = {Family::kOpen, Family::kCluttered,
                                            Family::kOneSideBlocked, Family::kNarrow,
                                            Family::kUnreachable};

/// "open", "cluttered", "one_side_blocked", "narrow", "unreachable", "far".
std::string_view ToString(Family family);
/// @throws ambidex::InputError naming `option` and the known names for an unknown name.
Family ParseFamily(std::string_view name, std::string_view option = "--family");

/// The ranges the generator draws from (metres, radians).
struct KitchenParams {
  std::filesystem::path robot;          ///< URDF (absolute, or relative to the working folder)
  std::filesystem::path end_effectors;  ///< its end-effector file
  double sideboard_height_min = 0.80, sideboard_height_max = 1.00;
  double sideboard_depth_min = 0.45, sideboard_depth_max = 0.70;
  double sideboard_front_min = 0.35, sideboard_front_max = 0.50;  ///< front edge, ahead of base
  /// Chance that the start head pose does not see the sideboard (straight ahead or turned away).
  double blind_head_probability = 0.2;
  /// Chance that the arms start slightly raised instead of hanging at zero.
  double raised_arms_probability = 0.5;
  double raised_arms_max = 0.35;  ///< largest shoulder / elbow offset of a raised start [rad]
  int max_draws = 400;            ///< draws per scene before giving up (InputError)
  int ik_attempts = 200;          ///< IK restarts per grasp when checking reachability
};

/// A generated scene and what the generator knows about it.
struct GeneratedScene {
  Family family = Family::kOpen;
  std::uint64_t seed = 0;
  scene::Scene scene;
  /// Per end effector, the grasps that have a collision-free IK solution (arm chains); far: from
  /// the base driven back to where the kitchen was drawn.
  std::map<std::string, std::vector<std::string>> reachable;
  bool target_in_view = false;  ///< the start head pose sees the target
  int draws = 0;                ///< draws it took
};

/// Generates the scene of `family` and `seed`.
/// @throws ambidex::InputError when the robot files do not load or no draw keeps the promise
///   within max_draws.
GeneratedScene GenerateKitchen(Family family, std::uint64_t seed, const KitchenParams& params);

}  // namespace ambidex::scenegen
