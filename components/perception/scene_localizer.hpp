#pragma once
/// @file
/// Simulated 6D localization of the scene's objects and obstacles by the head's stereo cameras
/// (paper section III: the perceived poses build the planner's virtual scene).
///
/// Each body is observed at its frame origin: the TRUE position is projected into both true
/// cameras with pixel noise and triangulated through the BELIEVED cameras (StereoHead). The
/// orientation is the true rotation relative to the true left camera, composed with the believed
/// camera rotation and a small random rotation. So with exact encoders the perceived pose equals
/// the truth up to noise, and with encoder offsets on the neck or hip the whole perceived scene is
/// displaced by the head's error, as on ARMAR-III. A body is seen when both cameras see its origin
/// or, for a large body (furniture: bounding radius of at least partial_view_radius), one of the
/// points of its surface (SurfacePoints: a box's corners and face centres, a cylinder's rims): a
/// sideboard whose centre lies below its top and out of view is localized from its visible part,
/// whose observed point fixes the origin through the body's model. A small object needs its
/// centre in view (a hand in front of it hides it). Bodies not seen are not reported.
/// Self-occlusion by the robot's links is not modelled.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "components/perception/stereo_head.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::perception {

/// Parameters of SceneLocalizer.
struct SceneLocalizerParams {
  /// Std of the angle of the random rotation added to each perceived orientation [rad], >= 0.
  double orientation_noise_std = 0.005;
  /// Bodies at least this large (bounding radius) are also seen from a part (SurfacePoints) [m].
  double partial_view_radius = 0.15;
};

/// What a body of the scene is.
enum class BodyKind { kObject, kObstacle };

/// One perceived body.
struct PerceivedBody {
  BodyKind kind = BodyKind::kObject;
  int index = -1;    ///< index into Scene::objects or Scene::obstacles
  std::string name;  ///< the scene's name of the body
  /// Perceived pose of the body frame in the robot's (believed) base_link frame.
  Eigen::Isometry3d pose_in_base = Eigen::Isometry3d::Identity();
};

/// The points of a shape (its frame) the localizer looks for when the origin is out of view: a
/// box's 6 face centres and 8 corners, 4 points on each rim of a cylinder and its 2 cap centres,
/// a sphere's or capsule's 6 extreme points.
std::vector<Eigen::Vector3d> SurfacePoints(const geometry::Shape& shape);

/// Localizes the bodies of one true scene. Holds a copy of their true poses, which the caller
/// updates when the truth moves (SetTrueWorldPose, e.g. from the simulator's object list).
class SceneLocalizer final {
 public:
  /// @param truth the true scene (objects and obstacles with their world poses, robot_pose).
  /// @throws InputError when orientation_noise_std is negative or not finite.
  SceneLocalizer(const scene::Scene& truth, const SceneLocalizerParams& params = {});

  /// Observes every body once through `head` (which must be Update()d with the current true and
  /// believed joints) and writes the visible ones to `out` (cleared first; objects, then
  /// obstacles, in scene order). Draws noise from head.rng().
  void Localize(StereoHead& head, std::vector<PerceivedBody>& out) const;

  /// The true pose of a body in the true base_link frame (for tests and error reports).
  const Eigen::Isometry3d& true_pose_in_base(BodyKind kind, int index) const;

  /// Number of bodies (objects, then obstacles, in scene order).
  std::size_t num_bodies() const { return bodies_.size(); }
  /// The body called `name` (an object or obstacle of the scene), or -1.
  int FindBody(std::string_view name) const;
  /// Moves body `body` (see FindBody) to a new true pose in the WORLD frame (the robot stays at
  /// the scene's robot_pose). @pre body < num_bodies(). Does not allocate.
  void SetTrueWorldPose(std::size_t body, const Eigen::Isometry3d& pose_in_world);

 private:
  struct Body {
    BodyKind kind;
    int index;
    std::string name;
    Eigen::Isometry3d pose_in_base;
    std::vector<Eigen::Vector3d> points;  ///< SurfacePoints of its shape
  };
  SceneLocalizerParams params_;
  Eigen::Isometry3d world_to_base_ = Eigen::Isometry3d::Identity();
  std::vector<Body> bodies_;
};

/// A random rotation of angle ~ N(0, angle_std) about a uniformly random axis, drawn from rng.
Eigen::Matrix3d RandomSmallRotation(double angle_std, std::mt19937_64& rng);

}  // namespace ambidex::perception
