#pragma once
/// @file
/// collision::SegmentValidator on the sphere model: lane forward kinematics of only the frames
/// that carry spheres (SphereKinematics), then robot-vs-world (link bounding sphere first, then
/// the link's spheres, moved into the world only when some obstacle is near the link) and
/// self-collision (the model's pairs, i.e. the SRDF's enabled pairs: link pair bounding spheres
/// first, then sphere pairs). No allocation in IsValid or SegmentValid. Robot-agnostic: the
/// planning joints are any subset of the tree's dofs (an end effector's chain); the other joints
/// stay at a base configuration.
///
/// Speed: sphere centres and radii are kept as structure of arrays. An edge is checked VAMP-style
/// (SegmentValid): q_b alone, then the other states in bisection order, 8 states at a time in
/// float (SpherePrecision::kFloat, the default; 4 in double), every value of the kinematics and of
/// the sphere tests kept per lane so one loop serves the whole batch (explicit SIMD vectors over
/// the lanes, sphere_lanes.hpp, AVX2 or the x86-64 baseline picked at construction); the first
/// invalid batch ends the check. The (link, obstacle) pair that rejected the last state is tried
/// first (a blocked edge is usually blocked by the same obstacle as the last one). Lane w performs
/// the exact floating-point operations of a single-state check of the same precision on that state,
/// so both answer the same. The float model pads every sphere by kFloatMargin, so it is
/// conservative against the double model.
///
/// Clearance: FreeRadius (see SphereClearanceValidator, the collision::ClearanceValidator view):
/// a point of link l moves at most sum_i reach(l, i) |dq_i| per unit of a joint motion dq, where
/// reach(l, i) bounds the distance of the link's sphere centres from joint i (the sum of the
/// fixed joint offsets between them, configuration independent; 1 for a prismatic joint).
/// FreeRadius divides each link's distance to the obstacles (and each self pair's distance by the
/// pair's two bounds) by that rate, so the edge validator can skip states that this bound proves
/// free.
///
/// Edges: MakeEdgeValidator() returns the collision layer's DiscreteMotionValidator on this
/// validator at a joint-space L2 spacing (default 1/32 rad, MotionBenchMaker / VAMP); it hands
/// whole edges to SegmentValid.
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/validator.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/sphere_collision/sphere_kinematics.hpp"
#include "framework/robotics/sphere_collision/sphere_robot_model.hpp"
#include "framework/robotics/sphere_collision/sphere_world.hpp"

namespace ambidex::sphere_collision {

/// The default edge spacing: 1/32 rad of joint-space L2 length.
inline constexpr double kDefaultEdgeSpacing = 1.0 / 32.0;

/// Arithmetic of the validity checks (kinematics, sphere centres, obstacle and self tests).
enum class SpherePrecision {
  kDouble,  ///< double, 4 edge states a batch: the reference model
  kFloat,   ///< float, 8 edge states a batch, every radius padded by kFloatMargin
};

/// The padding of every robot sphere (and link bounding sphere) in float checks, metres: a bound
/// on the float error of a sphere centre and of the float distance tests (derivation in
/// sphere_state_validator.cpp, measured in mbm_simd_test), so a state the float check calls free
/// is free in the double model.
inline constexpr double kFloatMargin = 5e-5;

/// Settings of a SphereStateValidator.
struct SphereStateValidatorParams {
  bool check_limits = true;    ///< reject states outside the tree's joint limits
  bool self_collision = true;  ///< check the model's self-collision pairs
  /// false: the x86-64 baseline (SSE2) kernels even when the CPU has AVX2; same answers, bit for
  /// bit (tests compare them). true: AVX2 when the CPU has it.
  bool simd = true;
  /// kFloat: float checks (8 lanes a batch, padded by kFloatMargin: float "free" implies double
  /// "free"; docs/decisions/011-float-sphere-check.md); kDouble: the double reference model.
  /// FreeRadius's clearances are double either way (padded by 2 kFloatMargin under kFloat, so
  /// its proven-free states are float-free).
  SpherePrecision precision = SpherePrecision::kFloat;
};

/// Validity of configurations of `dofs` against a SphereWorld. Not thread-safe (scratch
/// buffers); Clone() one per thread.
class SphereStateValidator final : public collision::SegmentValidator {
 public:
  /// @param tree the robot; @param robot its sphere model; @param world the obstacles (all
  ///   shared, immutable).
  /// @param dofs tree configuration index of each planning joint, in the validator's order.
  /// @param base full configuration (tree.num_dofs()) for the joints not in `dofs`; empty: the
  ///   tree's neutral configuration.
  /// @throws ambidex::InputError if a dof index is out of range or `base` has the wrong size.
  SphereStateValidator(std::shared_ptr<const model::KinematicTree> tree,
                       std::shared_ptr<const SphereRobotModel> robot,
                       std::shared_ptr<const SphereWorld> world, std::vector<int> dofs,
                       Eigen::VectorXd base = {}, SphereStateValidatorParams params = {});

  bool IsValid(std::span<const double> q) override;
  std::size_t dof() const override { return dofs_.size(); }
  std::uint64_t state_checks() const override { return state_checks_; }
  void ResetCounters() override { state_checks_ = 0; }
  std::unique_ptr<collision::StateValidator> Clone() const override;
  bool SegmentValid(std::span<const double> q_a, std::span<const double> q_b, std::size_t n,
                    std::size_t& checked) override;
  /// collision::ClearanceValidator::FreeRadius on this validator (one state check).
  double FreeRadius(std::span<const double> q, std::span<const double> d, double cap);

  /// Replaces the obstacles (so one validator, and the planners bound to it, serve a whole
  /// problem set). Not real-time safe. @throws ambidex::InputError if `world` is null.
  void SetWorld(std::shared_ptr<const SphereWorld> world);

  /// World centres of the robot's spheres for the last state checked (for tests and tools;
  /// copies; after SegmentValid, the first state of the last batch), in the precision of that
  /// check (float values widened to double under kFloat; FreeRadius evaluates in double).
  std::vector<Eigen::Vector3d> world_centers() const;
  /// The motion bound reach(link group, planning joint) described above (m, or 1 for a
  /// prismatic joint); 0 when the joint does not move the link.
  double reach(std::size_t link_group, std::size_t joint) const {
    return reach_[link_group * dofs_.size() + joint];
  }
  const SphereRobotModel& robot() const { return *robot_; }
  /// True when the checks run the AVX2 kernels (params.simd and the CPU has AVX2).
  bool avx2() const { return avx2_; }
  const SphereWorld& world() const { return *world_; }

 private:
  std::shared_ptr<const model::KinematicTree> tree_;
  std::shared_ptr<const SphereRobotModel> robot_;
  std::shared_ptr<const SphereWorld> world_;
  std::vector<int> dofs_;
  SphereStateValidatorParams params_;
  // The lane kernels: T = double or float, Isa = lane layout, W = 1 or kBatchLanes<T>.
  /// True when any of the W states (planning joint i of lane w at q[i * W + w]) is invalid.
  template <class T, int W>
  bool AnyInvalid(const double* q);
  template <class T, class Isa, int W>
  bool AnyInvalidBody(const double* q);
  template <class T, int W>
  bool AnyInvalidAvx2(const double* q);
  template <class T, int W>
  bool AnyInvalidBase(const double* q);
  template <class T>
  bool SegmentValidIn(std::span<const double> q_a, std::span<const double> q_b, std::size_t n,
                      std::size_t& checked);
  /// Kinematics and link bounding sphere centres of W states; starts a new evaluation.
  template <class T, class Isa, int W>
  void Prepare(const T* q);
  template <class T, class Isa, int W>
  void Transform(std::size_t g);
  template <class T, class Isa, int W>
  bool LinkHitsWorld(std::size_t g);
  template <class T, class Isa, int W>
  bool HitsObstacle(std::size_t g, std::size_t slot);
  template <class T, class Isa, int W>
  bool SelfHits();
  template <class T>
  void WorldCentersIn(std::vector<Eigen::Vector3d>& out) const;
  static Eigen::VectorXd CheckedBase(const model::KinematicTree* tree,
                                     const SphereRobotModel* robot, const SphereWorld* world,
                                     const std::vector<int>& dofs, Eigen::VectorXd base);
  double EvaluateClearance(std::span<const double> q, std::span<const double> d, double cap);
  double LinkClearance(std::size_t g, double cap) const;
  void ComputeReach();

  Eigen::VectorXd q_full_;
  SphereKinematics kin_;
  bool avx2_ = false;   // the AVX2 instantiation of the lane kernels (else the baseline)
  bool float_ = false;  // params_.precision == kFloat
  std::vector<std::size_t> frame_of_group_;  // kinematics frame of each link group
  std::vector<double> qlanes_;               // interpolated states, dof x kFloatLanes
  /// The arrays of the checks in one precision, structure of arrays: local centres and radii of
  /// every sphere (radii padded under float); world centres per lane (sphere i, lane w at
  /// i * W + w), valid for group g when stamp_[g] == epoch_; link bounding spheres; the
  /// obstacles' bounding spheres (one branch-free loop per link marks the obstacles that some
  /// lane's link bound can touch; padded to a multiple of 8 with far-away dummies) and their
  /// test parameters (kParams per slot, rebuilt by SetWorld).
  template <class T>
  struct Arrays {
    std::vector<T> frames;  // SphereKinematics output, kBatchLanes<T> wide
    std::vector<T> q;       // the states converted to T
    std::vector<T> lx, ly, lz, r;
    std::vector<T> wx, wy, wz;
    std::vector<T> blx, bly, blz, brad;  // link bounding spheres: local centre, radius
    std::vector<T> bx, by, bz;           // their world centres per lane
    std::vector<T> ox, oy, oz, orad;
    std::vector<T> oparam;
    std::vector<std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>> candidate;
  };
  static constexpr std::size_t kParams = 16;
  Arrays<double> d_;
  Arrays<float> f_;
  template <class T>
  Arrays<T>& arrays() {
    if constexpr (sizeof(T) == 4) {
      return f_;
    } else {
      return d_;
    }
  }
  template <class T>
  const Arrays<T>& arrays() const {
    return const_cast<SphereStateValidator*>(this)->arrays<T>();
  }
  template <class T>
  void FillArrays(double pad);
  template <class T>
  void IndexWorldIn();
  std::vector<double> rc_;  // FreeRadius's radii (padded by 2 kFloatMargin under float)
  double clear_pad_ = 0.0;
  std::vector<std::uint64_t> stamp_;
  std::uint64_t epoch_ = 0;
  std::vector<int> okind_;
  std::vector<std::size_t> oindex_;
  void IndexWorld();
  bool last_float_ = false;  // the last evaluation's precision
  int last_lanes_ = 1;
  // The last rejecting (link group, obstacle slot of Arrays::ox); group -1: none.
  struct Hint {
    int group = -1;
    std::size_t slot = 0;
  } hint_;
  std::vector<Eigen::Vector3d> bound_centers_;  // clearance mode (one state)
  std::vector<double> reach_;                   // link groups x planning joints
  std::vector<double> rates_;  // per link group, for the current FreeRadius direction
  bool clearance_ok_ = true;   // false: reach is unbounded (an unlimited prismatic joint)
  std::uint64_t state_checks_ = 0;
};

/// The collision::ClearanceValidator view of a SphereStateValidator, for the opt-in
/// clearance-aware edge check (DiscreteMotionValidatorParams::use_clearance). Why a separate
/// object: the validator is a SegmentValidator, and one class cannot be both interfaces without
/// virtual inheritance in framework/robotics/collision. Same answers and counters as the validator.
class SphereClearanceValidator final : public collision::ClearanceValidator {
 public:
  /// @param states the validator (not owned; must outlive this object).
  explicit SphereClearanceValidator(SphereStateValidator& states) : states_(&states) {}
  /// Owns `states`. @throws ambidex::InputError if it is null.
  explicit SphereClearanceValidator(std::unique_ptr<SphereStateValidator> states);

  bool IsValid(std::span<const double> q) override { return states_->IsValid(q); }
  std::size_t dof() const override { return states_->dof(); }
  std::uint64_t state_checks() const override { return states_->state_checks(); }
  void ResetCounters() override { states_->ResetCounters(); }
  std::unique_ptr<collision::StateValidator> Clone() const override;
  double FreeRadius(std::span<const double> q, std::span<const double> d, double cap) override {
    return states_->FreeRadius(q, d, cap);
  }

 private:
  std::unique_ptr<SphereStateValidator> owned_;
  SphereStateValidator* states_;
};

/// An edge validator on `states` at a joint-space L2 spacing of `spacing` (bisection order).
/// @throws ambidex::InputError if spacing is not > 0.
std::unique_ptr<collision::DiscreteMotionValidator> MakeEdgeValidator(
    collision::StateValidator& states, double spacing = kDefaultEdgeSpacing);

}  // namespace ambidex::sphere_collision
