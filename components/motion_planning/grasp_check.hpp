#pragma once
/// @file
/// Grasp checks: each hand placed rigidly at each grasp of a scene, before any planning. Why: a
/// grasp whose TCP lies inside its object, or whose palm lies inside it, is a mistake in the scene
/// file. With the whole hand allowed to touch the target such a grasp was planned and executed,
/// and the hand pushed the object; with only the contact shapes allowed (the end effector's
/// `contact_shapes`) the planner can never reach it. Either way the user needs to hear which grasp
/// is wrong and by how much, with its file:line:col.
///
/// No IK is needed: the links below an end effector's last chain joint move rigidly with its TCP,
/// so their poses at a grasp follow from the grasp pose alone. The forearm is not placed: its pose
/// relative to the TCP depends on the wrist joints, which only IK chooses; the planner checks it
/// against the target at every state (it is never allowed to touch).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "framework/robotics/geometry/shape.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::planning {

/// The scene's start as a configuration of `tree`: the joints it names at their values, the
/// others at 0. @throws ambidex::InputError for a joint `tree` does not have.
Eigen::VectorXd StartConfiguration(const scene::Scene& scene, const model::KinematicTree& tree);

/// Checks that every grasp set of `scene` names an end effector of `eefs` and every start joint
/// a movable joint of `tree` (scene::ValidateEndEffectors, scene::ValidateJoints).
/// @throws ambidex::InputError with file:line:col of the first unknown name.
void ValidateNames(const scene::Scene& scene, const model::KinematicTree& tree,
                   const model::EndEffectorSet& eefs);

/// One collision shape of a hand, placed in the hand's TCP frame.
struct HandShape {
  std::string link;             ///< the tree link that carries it
  std::string name;             ///< its URDF `<collision name>`; empty when unnamed
  std::size_t link_index = 0;   ///< tree link index
  std::size_t index = 0;        ///< index in that link's collision list
  geometry::PlacedShape shape;  ///< pose in the TCP frame
  /// May touch the grasped object: one of the end effector's contact shapes, or, for an end
  /// effector that names none, any shape of a hand link (every hand link may touch then).
  bool contact = false;

  /// "palm" for a named shape, else "hand_left shape 1" (for messages).
  std::string Label() const;
};

/// The shapes of every link the last chain joint of `eef` moves (the hand links and any link
/// between that joint and the hand), posed relative to the TCP with the tree at configuration
/// `q_full` (only joints below the last chain joint matter, e.g. a gripper's finger joints).
/// @throws ambidex::InputError when `eef` is unknown or `q_full` has the wrong size.
std::vector<HandShape> HandShapes(const model::KinematicTree& tree,
                                  const model::EndEffectorSet& eefs, std::string_view eef,
                                  const Eigen::VectorXd& q_full);

/// A non-contact hand shape that comes too close to the object at a grasp.
struct HandOverlap {
  const HandShape* shape = nullptr;
  /// Penetration depth [m] (libccd MPR); 0 when the shape lies within the margin only.
  double depth = 0.0;
};

/// The non-contact shapes of `hand` that, with the TCP at `tcp_in_object`, come within `margin`
/// (>= 0) of `object` (centred on the object frame), deepest first. Pointers into `hand`.
std::vector<HandOverlap> NonContactOverlaps(const std::vector<HandShape>& hand,
                                            const geometry::Shape& object,
                                            const Eigen::Isometry3d& tcp_in_object,
                                            double margin = 0.0);

/// A hand shape that comes too close to a body other than the grasped object at a grasp.
struct HandBlock {
  const HandShape* shape = nullptr;
  std::string body;  ///< the scene obstacle or object it comes within the margin of
};

/// How far an accepted TCP pose may lie from the grasp (the IK's tolerances).
struct PoseTolerance {
  double position = 0.0;  ///< [m]
  double angle = 0.0;     ///< [rad]
};

/// The first hand shape (in `hand` order) that, with the TCP anywhere within `tolerance` of
/// `tcp_in_world`, comes within `margin` of an obstacle or an object of `scene` other than the
/// object named `target`, and that body (obstacles first, in file order); nothing when the hand
/// may be clear. Conservative: a shape whose centre lies r from the TCP moves by at most
/// position + angle * (r + its bounding radius) within the tolerance, so it is tested with the
/// margin less that much. Why: the hand's pose at a grasp is fixed by the grasp, so a hand in
/// clutter or a wall there rules the grasp out for every arm configuration, and the planner
/// need not spend IK restarts on it. Pointers into `hand`.
std::optional<HandBlock> BlockingBody(const std::vector<HandShape>& hand, const scene::Scene& scene,
                                      std::string_view target,
                                      const Eigen::Isometry3d& tcp_in_world, double margin,
                                      PoseTolerance tolerance = {});

/// Settings of CheckGrasps.
struct GraspCheckParams {
  /// Warn when non-contact hand geometry penetrates the object deeper than this [m]. Why 5 mm:
  /// execution itself ends within a few mm of the grasp (the demo's final TCP error target is
  /// 5 mm) and the issue's bound on how far the object may move before the close is 5 mm; an
  /// overlap below that is within what execution produces anyway, one beyond it pushes the
  /// object further than a good grasp may. The planner refuses any overlap (GraspPlanningProblem)
  /// whatever this is.
  double max_depth = 0.005;

  /// @throws ambidex::InputError naming `--depth` when max_depth is negative or not finite.
  void Validate() const;
};

/// What is wrong with a grasp.
enum class GraspIssue {
  kTcpInside,   ///< the TCP lies inside the object
  kPalmInside,  ///< non-contact hand geometry (palm, wrist) penetrates the object
};

/// One warning about one grasp.
struct GraspWarning {
  GraspIssue issue = GraspIssue::kTcpInside;
  std::string eef;
  std::string grasp;
  std::string object;
  std::string file;             ///< the scene file
  scene::SourceLocation where;  ///< of the grasp entry
  std::string shape;            ///< the penetrating shape's label (kPalmInside)
  double depth = 0.0;           ///< [m] the TCP's depth below the surface, or the penetration depth

  /// "scenes/x.yaml:31:11: grasp 'l_center' of end effector 'left': palm 28.4 mm inside
  /// 'mashed_potatoes' (more than 5.0 mm)" style text.
  std::string Message(const GraspCheckParams& params = {}) const;
  /// "tcp_inside" / "palm_inside".
  const char* IssueName() const;
};

/// Checks every grasp of every object of `scene` with the hand of its end effector placed at it
/// (robot at the scene's start configuration for joints below the wrist): the TCP inside the
/// object, and non-contact hand shapes penetrating it deeper than params.max_depth. Warnings in
/// file order (objects, end effectors, grasps), TCP before palm for one grasp.
/// @throws ambidex::InputError with file:line:col for a grasp set of an unknown end effector,
///   or naming `--depth` for invalid params.
std::vector<GraspWarning> CheckGrasps(const scene::Scene& scene, const model::KinematicTree& tree,
                                      const model::EndEffectorSet& eefs,
                                      const GraspCheckParams& params = {});

/// Loads the scene's robot and end-effector files and checks the scene as above.
/// @throws ambidex::InputError for unreadable files (file:line:col) or as above.
std::vector<GraspWarning> CheckGrasps(const scene::Scene& scene,
                                      const GraspCheckParams& params = {});

}  // namespace ambidex::planning
