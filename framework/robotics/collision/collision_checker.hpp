#pragma once
/// @file
/// Robot-vs-world and self-collision checking of one configuration, given the link poses the
/// caller computed (FK is not the checker's business, so any robot and any FK fit).
///
/// Why the layers: a check of ARMAR-III against the kitchen is 20 robot shapes against 6 bodies
/// plus ~60 link pairs; almost all of them are far apart. Each candidate goes through
///   1. link bounding sphere vs body bounding sphere (one distance),
///   2. link bounding sphere vs the body's exact shape (closed-form point distance; this is what
///      makes a large sideboard box cheap),
///   3. the same two tests per shape of the link,
///   4. the shape's sphere cover (sphere_cover.hpp) vs the other exact shape (closed form),
///   5. the exact primitive test (closed form for sphere/capsule pairs, else libccd GJK/MPR).
/// On random arm configurations in the kitchen 0.13 pairs per check reach step 5.
/// Every layer is conservative (it only drops pairs that cannot collide), so the result equals the
/// brute-force exact test of all pairs. All buffers are sized in the constructor: checks never
/// allocate. The checker is copyable: copy it for another thread.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framework/robotics/collision/collision_world.hpp"
#include "framework/robotics/collision/motion_bound.hpp"
#include "framework/robotics/collision/primitives.hpp"
#include "framework/robotics/collision/robot_collision_model.hpp"
#include "framework/robotics/collision/sphere_cover.hpp"

namespace ambidex::collision {

/// Settings of a CollisionChecker.
struct CollisionCheckerParams {
  /// Safety margin between robot and world bodies, metres: closer than this counts as collision.
  double world_margin = 0.0;
  /// Safety margin between two links of the robot, metres.
  double self_margin = 0.0;
  /// Check self-collisions (pairs of links not ignored by the model).
  bool check_self = true;
  /// libccd settings for pairs without a closed form.
  ConvexTestParams convex;
  /// Mid phase with conservative sphere covers of the robot's shapes (sphere_cover.hpp): a pair
  /// goes to the exact test only if a covering sphere of one shape touches the other shape.
  bool sphere_cover = true;
  double sphere_cover_tolerance = 0.15;  ///< covering sphere radius <= (1 + this) x shape radius
  std::size_t max_cover_spheres = 8;     ///< per shape
};

/// What collided.
enum class CollisionKind { kNone, kWorld, kSelf };

/// One colliding pair: a link and a world body (kWorld) or two links (kSelf).
struct CollisionPair {
  CollisionKind kind = CollisionKind::kNone;
  std::size_t link = 0;
  std::size_t other = 0;  ///< body index (kWorld) or second link (kSelf)
};

/// Checks configurations of one robot against one static world.
class CollisionChecker final {
 public:
  /// @param model the robot's shapes per link and its ignored pairs.
  /// @param world the static bodies, in the frame of the link poses given to the checks.
  /// @throws ambidex::InputError if a shape or ignored pair names a link >= model.num_links, or a
  ///   margin is negative.
  CollisionChecker(RobotCollisionModel model, CollisionWorld world,
                   CollisionCheckerParams params = {});

  /// True if the robot at these link poses collides with the world or itself (beyond the ignored
  /// pairs and the allowed touches). Stops at the first collision. Counts one check.
  /// Real-time safe (no allocation).
  /// @pre link_poses.size() == model().num_links.
  bool InCollision(std::span<const Eigen::Isometry3d> link_poses);

  /// As InCollision, but says which pair collided first (kind kNone when collision-free).
  /// Real-time safe.
  CollisionPair FirstCollision(std::span<const Eigen::Isometry3d> link_poses);

  /// The index of the first of `count` configurations that collides, or `count` when none does:
  /// the answer of InCollision on each in turn (stops at the first collision; counts one check
  /// per configuration examined). Why: the states of one edge block are culled together first:
  /// a pair whose link spheres, grown to hold the link at every state of the block, cannot touch
  /// is dropped for the whole block, so each state checks only the few pairs left.
  /// Real-time safe (no allocation).
  /// @param poses `count` consecutive spans of model().num_links link poses. Only checked_links()
  ///   need differ between them; every link with shapes must be valid (as for InCollision).
  std::size_t FirstCollidingState(std::span<const Eigen::Isometry3d> poses, std::size_t count);

  /// InCollision's answer plus, for a collision-free configuration, a proof that its
  /// neighbourhood is free too: the largest tau in [0, cap] it can show such that no checked pair
  /// comes within its margin while every link l moves at most tau * link_speed[l] metres from
  /// where it is (a robot-world pair closes by at most its link's motion, a self pair by the sum
  /// of both). Why: an edge validator that knows how far each link can move per unit of the edge
  /// parameter (RobotStateValidatorParams::motion_bound) then skips every state within tau of a
  /// checked one instead of checking each at the fixed resolution. The distances are lower bounds
  /// from the same layers as InCollision (bounding spheres, closed-form point distances of the
  /// sphere covers); a pair without a positive bound goes to the exact test, and then tau is 0.
  /// Returns a negative value iff InCollision(link_poses) would be true. Counts one check.
  /// The pair that limited the previous call is evaluated first (its small bound lets the
  /// bounding-sphere tests drop most other pairs); the order changes neither the answer nor the
  /// soundness of tau. Real-time safe (no allocation).
  /// @param link_speed size model().num_links, metres per unit of tau, >= 0 (0: a link that does
  ///   not move, whose pairs then only need to be free now).
  /// @param step when > 0, the caller only uses tau in whole multiples of `step` (its lattice):
  ///   tau is rounded down to one (a proof below one step is 0, and pairs whose bound cannot
  ///   lower the rounded tau are not evaluated further). `cap` should then be a multiple too.
  /// @pre link_poses.size() == model().num_links.
  double FreeTime(std::span<const Eigen::Isometry3d> link_poses, std::span<const double> link_speed,
                  double cap, double step = 0.0) {
    return FreeTime(link_poses, LinkMotion{link_speed, {}, {}, 1}, cap, step);
  }

  /// The same with a motion bound that may grow faster than linearly in tau and may bound self
  /// pairs by their relative motion (motion_bound.hpp, LinkMotion): a robot-world pair at
  /// distance d proves tau while tau * linear + tau^2 * quadratic < d, a self pair the same with
  /// the sum of both links' entries at their common depth.
  double FreeTime(std::span<const Eigen::Isometry3d> link_poses, const LinkMotion& motion,
                  double cap, double step = 0.0);

  /// Every colliding pair (no early exit). For diagnostics and tests; allocates.
  std::vector<CollisionPair> AllCollisions(std::span<const Eigen::Isometry3d> link_poses);

  /// Allows (or forbids again) contact between every shape of `link` and world body `body`: the
  /// grasping hand's links may touch the target object. Forbidding also forbids the link's shapes
  /// allowed one by one. @throws ambidex::InputError on an index out of range.
  void AllowTouch(std::size_t link, std::size_t body, bool allowed = true);

  /// Allows contact between every link of `links` and `body`.
  void AllowTouch(std::span<const std::size_t> links, std::size_t body);

  /// Allows contact between one shape of `link`, the `shape`-th of that link in the model's order
  /// (RobotCollisionModel::shapes), and `body`; the link's other shapes stay checked against it.
  /// Why: a hand is one rigid link whose fingers must touch the target while its palm must not
  /// (the end effector's contact shapes). A link whose shapes are all allowed is treated as
  /// AllowTouch(link, body). Checks of a partly allowed pair go through the same layers, with
  /// the link's bounding sphere still holding every shape (conservative), and skip the allowed
  /// shapes in the per-shape layers. @throws ambidex::InputError on an index out of range.
  void AllowShapeTouch(std::size_t link, std::size_t shape, std::size_t body);

  /// Forbids every contact allowed by AllowTouch or AllowShapeTouch.
  void ClearAllowedTouches();

  /// Whether every shape of `link` may touch `body`.
  bool touch_allowed(std::size_t link, std::size_t body) const {
    return allowed_[link * world_.size() + body] == kTouchAll;
  }

  /// Whether the `shape`-th shape of `link` may touch `body`. @pre indices in range.
  bool shape_touch_allowed(std::size_t link, std::size_t shape, std::size_t body) const {
    const std::uint8_t a = allowed_[link * world_.size() + body];
    return a == kTouchAll ||
           (a == kTouchSome && shape_allowed_[(link_first_[link] + shape) * world_.size() + body]);
  }

  /// Restricts checks to the pairs that can change when only `links` move (a planning chain):
  /// robot-world pairs of moving links and self pairs with at least one moving link. The skipped
  /// pairs keep whatever state they have, so check one configuration with every link first
  /// (ClearMovingLinks) — the planner's start state. The poses of the other links are read at the
  /// first check after this call and cached: they must not change until the next
  /// SetMovingLinks / ClearMovingLinks. Not real-time safe.
  /// @throws ambidex::InputError on a link index out of range.
  void SetMovingLinks(std::span<const std::size_t> links);

  /// Checks every pair again (the default).
  void ClearMovingLinks();

  /// The links whose poses every check reads (the moving links with shapes, or every link with
  /// shapes without SetMovingLinks); the other links are read once and cached.
  std::span<const std::uint32_t> checked_links() const { return world_links_; }

  /// Changes whenever SetMovingLinks / ClearMovingLinks changes checked_links().
  std::uint64_t moving_links_version() const { return moving_version_; }

  /// Moves a world body (a re-localized object). Real-time safe.
  void SetBodyPose(std::size_t body, const Eigen::Isometry3d& pose);

  /// "link 'hand_left' vs body 'jar'" style text for a pair.
  std::string Describe(const CollisionPair& pair) const;

  /// Configurations checked (InCollision / FirstCollision / AllCollisions calls).
  std::uint64_t checks() const { return checks_; }
  /// Exact primitive tests run (the pairs that survived every bounding test).
  std::uint64_t exact_tests() const { return exact_tests_; }
  void ResetCounters() { checks_ = exact_tests_ = 0; }

  const RobotCollisionModel& model() const { return model_; }
  const CollisionWorld& world() const { return world_; }
  const CollisionCheckerParams& params() const { return params_; }
  /// The candidate self-collision link pairs (all pairs of links with shapes, minus ignored ones).
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& self_pairs() const {
    return self_pairs_;
  }

 private:
  template <bool kAll, typename OnHit>
  void Run(std::span<const Eigen::Isometry3d> link_poses, OnHit&& on_hit);
  const Eigen::Isometry3d& ShapeWorld(std::size_t s, std::size_t link,
                                      std::span<const Eigen::Isometry3d> link_poses);
  bool LinkBody(std::size_t link, std::size_t body, std::span<const Eigen::Isometry3d> link_poses);
  bool LinkLink(std::size_t a, std::size_t b, std::span<const Eigen::Isometry3d> link_poses);
  /// The world position of robot shape s's centre (cheaper than ShapeWorld: no rotation).
  const Eigen::Vector3d& ShapeCentre(std::size_t s, std::size_t link,
                                     std::span<const Eigen::Isometry3d> link_poses);
  /// True if a covering sphere of robot shape s (on the link at link_pose) comes within `margin`
  /// of the placed shape (other, pose).
  bool CoverTouches(std::size_t s, const Eigen::Isometry3d& link_pose, const geometry::Shape& other,
                    const Eigen::Isometry3d& pose, double margin);
  /// Updates the world positions of shape s's covering spheres for this check (stamped).
  void UpdateCover(std::size_t s, const Eigen::Isometry3d& link_pose);
  /// Lower bound on the distance between robot shape s's cover and the placed shape.
  double CoverDistance(std::size_t s, const Eigen::Isometry3d& link_pose,
                       const geometry::Shape& other, const Eigen::Isometry3d& pose);
  /// Updates the link bounding-sphere centres for a new check (++stamp_, as Run does).
  void BeginCheck(std::span<const Eigen::Isometry3d> link_poses);

  RobotCollisionModel model_;
  CollisionWorld world_;
  CollisionCheckerParams params_;

  // Robot shapes sorted by link: shapes of link L are [link_first_[L], link_first_[L+1]).
  std::vector<geometry::Shape> shape_;
  std::vector<Eigen::Isometry3d> shape_local_;
  std::vector<double> shape_radius_;
  std::vector<std::size_t> link_first_;
  // Covering spheres of shape s: [cover_first_[s], cover_first_[s+1]), in the link frame.
  std::vector<std::size_t> cover_first_;
  std::vector<Eigen::Vector3d> cover_local_;
  std::vector<double> cover_radius_;
  std::vector<Eigen::Vector3d> link_centre_local_;  // link bounding sphere, link frame
  std::vector<double> link_radius_;
  std::vector<std::uint32_t> active_links_;  // links with at least one shape
  std::vector<std::pair<std::uint32_t, std::uint32_t>> self_pairs_;
  // What Run() checks: all active links / self pairs, or those of the moving links.
  std::vector<std::uint32_t> world_links_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> checked_self_pairs_;
  std::vector<double> body_radius_;
  // Allowed touches: per link x body kTouchNone / kTouchAll / kTouchSome (then per shape x body
  // in shape_allowed_). The hot loops skip kTouchAll pairs; only a pair that survives the link
  // sphere tests reads shape_allowed_.
  static constexpr std::uint8_t kTouchNone = 0, kTouchAll = 1, kTouchSome = 2;
  std::vector<std::uint8_t> allowed_;        // num_links x bodies
  std::vector<std::uint8_t> shape_allowed_;  // shapes x bodies (sorted shape index)

  // Per-check scratch (sized once).
  std::vector<Eigen::Isometry3d> shape_world_;
  std::vector<std::uint64_t> shape_stamp_;
  std::vector<Eigen::Vector3d> shape_centre_world_;
  std::vector<std::uint64_t> shape_centre_stamp_;
  std::vector<Eigen::Vector3d> cover_world_;
  std::vector<std::uint64_t> cover_stamp_;
  std::vector<Eigen::Vector3d> link_centre_world_;
  std::uint64_t stamp_ = 0;
  // With SetMovingLinks, shapes of static links are transformed once and kept (stamp kForever).
  static constexpr std::uint64_t kForever = ~std::uint64_t{0};
  std::vector<std::uint8_t> shape_static_;
  std::vector<std::uint32_t>
      centre_links_;  // links whose bounding-sphere centre is updated per check
  bool static_centres_valid_ = true;

  std::uint64_t moving_version_ = 0;
  // FirstCollidingState: per-link moving flag, block spheres, surviving pairs (sized once).
  std::vector<std::uint8_t> moving_;
  std::vector<Eigen::Vector3d> block_centre_;
  std::vector<double> block_radius_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> world_candidates_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> self_candidates_;

  // FreeTime: the pair that last lowered tau (evaluated first by the next call).
  CollisionPair hint_;

  std::uint64_t checks_ = 0;
  std::uint64_t exact_tests_ = 0;
};

}  // namespace ambidex::collision
