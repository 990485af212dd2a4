#pragma once
/// @file
/// Forward kinematics of only the link frames that carry collision spheres (and their
/// ancestors), for W configurations at once. Why: a sphere check needs the rotation and
/// translation of a handful of frames, not every link pose of the tree as Isometry3d, and an
/// edge check evaluates several interpolated states together (VAMP-style lanes): every frame
/// value is kept as a structure of arrays over the W lanes, so each step of the chain is a
/// few multiply-adds on one SIMD vector of lanes (sphere_lanes.hpp).
///
/// Two precisions: double (4 lanes a batch) and float (8 lanes; Cephes' single-precision sin/cos
/// polynomials, the frame constants rounded to float). Exactness: lane w of Compute<W> performs
/// exactly the floating-point operations of Compute<1> of the same precision on that
/// configuration (no reassociation across lanes, no contraction: the
/// library is built with -ffp-contract=off), so a batched check answers bit for bit as a
/// single-state check, in the AVX2 and in the baseline instantiation (sphere_lanes.hpp).
/// Robot-agnostic: any tree, any subset of its dofs as planning joints.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::sphere_collision {

/// Values per frame in a Compute output: 9 rotation entries (row major), then 3 translation.
inline constexpr std::size_t kFrameValues = 12;
/// Lanes of a batch of element type T (one 32-byte vector): 4 doubles, 8 floats. Compute is
/// instantiated for W = 1 and W = kBatchLanes<T>, T = double or float.
template <class T>
inline constexpr int kBatchLanes = static_cast<int>(32 / sizeof(T));
/// The double batch (kBatchLanes<double>).
inline constexpr int kMaxLanes = kBatchLanes<double>;
/// The float batch (kBatchLanes<float>).
inline constexpr int kFloatLanes = kBatchLanes<float>;

/// Lane forward kinematics of the frames of a set of links. Immutable after construction
/// except SetBase; Compute is const, allocation-free and thread-safe.
class SphereKinematics final {
 public:
  /// @param tree the robot (must outlive this object).
  /// @param links tree link indices whose frames are needed (their ancestors are added).
  /// @param dofs tree configuration index of each planning joint (the lane input order).
  /// @param base full configuration for the joints that are not planning joints.
  /// @pre every index is in range, base.size() == tree.num_dofs().
  /// @param simd false: the x86-64 baseline code even when the CPU has AVX2 (same answers; for
  ///   tests). Otherwise AVX2 when the CPU has it (sphere_lanes.hpp).
  SphereKinematics(const model::KinematicTree& tree, std::span<const int> links,
                   std::span<const int> dofs, const Eigen::VectorXd& base, bool simd = true);

  /// True when Compute runs the AVX2 instantiation.
  bool avx2() const { return avx2_; }

  /// Frames computed (the tree root is frame 0, the identity).
  std::size_t num_frames() const { return num_frames_; }
  /// Frame index of a tree link, -1 when it is not computed.
  int frame_of_link(int link) const { return frame_of_link_[static_cast<std::size_t>(link)]; }

  /// Computes every frame for W configurations in precision T (double or float; W = 1 or
  /// kBatchLanes<T>). Real-time safe.
  /// @param q planning joint i of lane w at q[i * W + w].
  /// @param out value v of frame f for lane w at out[(f * kFrameValues + v) * W + w]; size
  ///   num_frames() * kFrameValues * W.
  template <int W, class T>
  void Compute(const T* q, T* out) const {
    if (avx2_) {
      ComputeAvx2<W>(q, out);
    } else {
      ComputeBase<W>(q, out);
    }
  }

 private:
  // Isa: the lane layout (sphere_lanes.hpp), one per instantiation.
  template <class Isa, int W, class T>
  void ComputeBody(const T* q, T* out) const;
  template <int W, class T>
  void ComputeAvx2(const T* q, T* out) const;
  template <int W, class T>
  void ComputeBase(const T* q, T* out) const;
  bool avx2_ = false;
  enum class Kind { kFixed, kRotX, kRotY, kRotZ, kRotGeneral, kPrismatic };
  template <class T>
  struct Step {
    std::size_t parent = 0;  // frame index
    std::size_t frame = 0;
    T r0[9];  // joint origin rotation, row major
    T t0[3];  // joint origin translation
    Kind kind = Kind::kFixed;
    T sign = 1;      // kRotX/Y/Z: the axis is sign * unit axis
    T axis[3];       // kRotGeneral, kPrismatic
    int input = -1;  // planning joint index, -1: the constant `value`
    T value = 0;     // joint value when input < 0
    // Nonzero pattern (Sparsify): column c of r0 has rn[c] nonzero rows rk[c][...]; t0 has tn
    // nonzero components tk[...].
    std::uint8_t rn[3] = {0, 0, 0}, rk[3][3] = {}, tn = 0, tk[3] = {};
  };
  template <class T>
  const std::vector<Step<T>>& steps() const {
    if constexpr (sizeof(T) == sizeof(float)) {
      return steps_f_;
    } else {
      return steps_;
    }
  }
  std::vector<Step<double>> steps_;
  std::vector<Step<float>> steps_f_;  // steps_ rounded to float
  std::vector<int> frame_of_link_;
  std::size_t num_frames_ = 1;
};

}  // namespace ambidex::sphere_collision
