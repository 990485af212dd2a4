#pragma once
/// @file
/// Online estimate of the hand's orientation error from the tracked marker (paper V-E's hybrid
/// hand pose, made unbiased).
///
/// Why: the hybrid hand pose takes the marker's position from vision and the hand orientation from
/// the believed kinematics. With encoder offsets on the arm, that orientation is off by up to a few
/// degrees, and since the marker sits centimetres from the TCP, the hybrid TCP is off by
/// millimetres (the fig. 9 residual). A position-only marker cannot see the orientation at one
/// configuration, but as the arm moves it is observed at many: the residual between the observed
/// marker and the kinematic marker over that history constrains the encoder offsets.
///
/// Model (the observations in the believed base_link, i.e. seen through the believed head):
///   p_obs = R(theta) (Root * FK(q - delta) * m - c) + c + t + noise
/// with delta the chain's encoder offsets (believed minus true), (theta, t) the rigid error of the
/// vision frame against the chain root (the head's and hip's offsets: no hand-eye calibration),
/// c a fixed reference point (the first observed kinematic marker) and m the marker in the TCP
/// frame. It is the maximum a posteriori estimate of x = (theta, t, delta) under Gaussian priors
/// (zero mean; an encoder calibration accuracy, a head-eye error) and isotropic Gaussian marker
/// noise, by one Gauss-Newton iteration over the stored observations per new frame (the problem is
/// nearly linear, so the iterations converge as frames arrive). Frames at the same configuration
/// (the hand standing still) are merged into one weighted mean, so a long stand does not flood the
/// buffer; when the buffer is full the oldest entry is replaced.
///
/// Relative frames (the marker against a static point seen in the same image). The vision frame's
/// rigid error is the head chain's encoder error at the frame's head configuration, so an active
/// head (GazeController) changes it while the arm moves: in the demo (5 mrad offsets) it moved by
/// 0.9 mrad and 1.4 mm over a gaze run, which a constant (theta, t) does not model. Given
/// `reference`, the perceived target of the same camera frame, Add() uses
/// y = observed - reference + anchor (anchor: the first frame's reference) instead of the marker:
/// the rigid error's translation cancels in the difference whatever the head does, and only its
/// rotation acts, on the short marker-to-target vector; y = R(theta) (kinematic marker - target) +
/// anchor, the same model with a constant t. The reference's noise is added to the frame's, so
/// with a still head absolute frames are better. The first accepted frame fixes the mode until
/// Reset(): a frame of the other kind is ignored (kIgnored). (Measured: this drift is not what
/// made the demo's estimate wrong with gaze on; that was its weak determination, max_tcp_std.)
///
/// Safety: a frame whose innovation is outside the Mahalanobis gate (its predicted covariance
/// includes the estimate's) is rejected as an outlier; the parameters are clamped to their bounds.
/// The estimate is used (usable()) only with enough accepted frames, no parameter at a bound, few
/// rejections, and when the data explain the orientation: the posterior standard deviation of the
/// TCP correction at the current configuration is at most max_std_ratio of its prior one. Otherwise
/// the caller keeps the plain hybrid pose. Since the estimate is a MAP with a zero-mean prior, data
/// that do not constrain a direction leave it at zero there. Add() and the queries do not
/// allocate (all buffers are sized in the constructor).
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/robotics/model/chain.hpp"

namespace ambidex::execution {

/// Parameters of MarkerCalibration.
struct MarkerCalibrationParams {
  /// Estimate the orientation error and use it in the hybrid hand pose when it is well
  /// conditioned (false: the plain hybrid pose, as in the paper).
  bool enabled = true;
  /// PathExecutor adds each marker frame relative to the target perceived in the same camera
  /// frame (MarkerSample::target_in_frame; frames without it are not added), so the head's
  /// rigid error cancels even while the head moves (see Add()); for an active head. false
  /// (default, a still head): absolute frames, without the target's noise (fig. 9: relative
  /// frames there left seed 6 at 5.06 mm against 4.2 mm).
  bool relative_to_target = false;
  /// Prior standard deviation of each chain joint's encoder offset [rad], > 0.
  double joint_offset_prior_std = 0.0175;
  /// Prior standard deviation of the vision frame's rotation error per axis [rad], > 0.
  double frame_rotation_prior_std = 0.035;
  /// Prior standard deviation of the vision frame's translation error per axis [m], > 0.
  double frame_translation_prior_std = 0.05;
  /// Standard deviation of one marker frame per axis when its viewpoint is unknown [m], > 0.
  double observation_std = 4e-3;
  /// With the viewpoint (the stereo rig's centre) known, a triangulated point's noise is
  /// anisotropic: lateral_std * z across the viewing ray and depth_std * z^2 along it, z the
  /// distance [m] (the defaults: 0.5 px pixel noise, focal 580 px, 9.3 cm baseline, with a
  /// margin). Each floored at min_observation_std. > 0.
  double lateral_std = 1e-3;          ///< [m per m of distance]
  double depth_std = 15e-3;           ///< [m per m^2 of distance]
  double min_observation_std = 5e-4;  ///< [m]
  /// Bounds of the estimate: |delta_i|, |theta| [rad] and |t| [m]; an estimate at a bound is
  /// clamped and not used. > 0.
  double max_joint_offset = 0.0524;
  double max_frame_rotation = 0.175;
  double max_frame_translation = 0.2;
  /// Mahalanobis gate of a frame's innovation (in standard deviations), > 0.
  double outlier_gate = 4.0;
  /// Rejected frames above this fraction of all frames make the estimate unusable, in [0, 1].
  double max_outlier_fraction = 0.2;
  /// Accepted frames before the estimate is used, >= 1.
  int min_observations = 30;
  /// The estimate is used when the posterior std of the TCP correction is at most this fraction
  /// of its prior std, in (0, 1]: the frames must have explained at least 1 - ratio^2 of the
  /// prior variance (a third with 0.8); see docs/decisions/012-marker-calibration-gates.md.
  double max_std_ratio = 0.8;
  /// And only when that posterior std is at most this [m], >= 0 (0: no absolute bound). The
  /// ratio alone trusts the prior: a 1 deg prior lets an estimate with a 2 mm std pass, which is
  /// worse than the plain ~1 mm hybrid pose; see docs/decisions/012-marker-calibration-gates.md.
  double max_tcp_std = 0.0;
  /// Stored observation entries, >= 2.
  int capacity = 256;
  /// A frame whose configuration is within this of the last entry's (every joint) is merged into
  /// it [rad], >= 0.
  double merge_tolerance = 2e-3;

  /// @throws InputError naming the first bad field.
  void Validate() const;
};

/// What Add() did with a frame.
enum class MarkerFrameResult {
  kAdded,
  kMerged,
  kRejected,
  kDisabled,
  kIgnored  ///< relative and absolute frames are not mixed (see Add())
};

/// The estimator for one chain and its marker. Not thread-safe.
class MarkerCalibration final {
 public:
  /// Most chain joints supported (the parameter vector has fixed maximum size).
  static constexpr int kMaxJoints = 14;
  static constexpr int kMaxParams = 6 + kMaxJoints;

  /// @param marker_in_tcp the marker in the chain tip's frame. @pre chain outlives this.
  /// @throws InputError on invalid params or a chain longer than kMaxJoints.
  MarkerCalibration(const model::Chain& chain, const Eigen::Vector3d& marker_in_tcp,
                    MarkerCalibrationParams params = {});

  /// Forgets every observation; the estimate is zero. Real-time safe.
  void Reset();

  /// One marker frame: `q` the believed chain configuration when the frame was captured, `root`
  /// the chain root's pose in base_link, `observed` the marker in base_link. Real-time safe.
  /// `viewpoint` (optional) is the stereo rig's centre in base_link: the frame's noise is then
  /// modelled along and across the viewing ray. `reference` (optional): a static point (the
  /// target) observed in the same camera frame; the frame is then relative (see the file
  /// comment). A non-finite reference is rejected.
  MarkerFrameResult Add(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Isometry3d& root,
                        const Eigen::Vector3d& observed,
                        const std::optional<Eigen::Vector3d>& viewpoint = std::nullopt,
                        const std::optional<Eigen::Vector3d>& reference = std::nullopt);

  /// The TCP orientation in the vision frame (base_link as perceived) at the believed `q`:
  /// R(theta) * root * FK(q - delta). Written into `rotation` when usable at q (return true);
  /// otherwise `rotation` is the plain kinematic one, root * FK(q), and false. Real-time safe.
  bool TcpOrientation(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Isometry3d& root,
                      Eigen::Matrix3d& rotation);

  /// The estimate (zero before any frame).
  Eigen::Vector3d frame_rotation() const { return x_.head<3>(); }
  Eigen::Vector3d frame_translation() const { return x_.segment<3>(3); }
  /// Chain-local encoder offsets (believed minus true) [rad].
  auto joint_offsets() const { return x_.tail(n_); }
  int accepted() const { return accepted_; }
  int rejected() const { return rejected_; }
  int entries() const { return count_; }
  /// The accepted frames are relative to a reference (see Add()).
  bool relative() const { return mode_ == Mode::kRelative; }
  /// Some parameter was at its bound after the last iteration.
  bool clamped() const { return clamped_; }
  /// Posterior / prior std of the TCP correction at the configuration of the last
  /// TcpOrientation() call (1 before any data).
  double std_ratio() const { return std_ratio_; }
  /// Posterior std of the TCP correction [m] at the same configuration (infinity before).
  double tcp_std() const { return tcp_std_; }
  const MarkerCalibrationParams& params() const { return params_; }

 private:
  using ParamVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParams, 1>;
  using ParamMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxParams, kMaxParams>;
  using Rows3 = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxParams>;

  /// Prediction h(x) of the marker at entry-like inputs and its Jacobian H (3 x 6+n).
  void Predict(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Isometry3d& root,
               Eigen::Vector3d& h, Rows3& jac);
  /// The noise covariance of one frame at `observed` seen from `viewpoint`.
  Eigen::Matrix3d FrameCovariance(const Eigen::Vector3d& observed,
                                  const std::optional<Eigen::Vector3d>& viewpoint) const;
  /// One Gauss-Newton iteration over the stored entries; updates x_, the covariance, clamped_.
  void Iterate();

  const model::Chain* chain_;
  Eigen::Vector3d marker_in_tcp_;
  MarkerCalibrationParams params_;
  int n_ = 0, m_ = 0;
  ParamVector x_, prior_info_;  ///< estimate; prior information (diagonal)
  ParamMatrix covariance_;      ///< posterior covariance at the last iteration
  ParamMatrix info_;
  ParamVector gradient_;
  Eigen::LDLT<ParamMatrix> ldlt_;
  Eigen::Vector3d reference_ = Eigen::Vector3d::Zero();
  enum class Mode { kUnset, kAbsolute, kRelative };
  Mode mode_ = Mode::kUnset;
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();  ///< the first relative frame's reference
  // Entries (ring buffer): mean configuration, root, mean observation, frame count.
  Eigen::MatrixXd entry_q_;
  std::vector<Eigen::Isometry3d> entry_root_;
  Eigen::Matrix3Xd entry_observed_;
  std::vector<Eigen::Matrix3d> entry_information_;  ///< inverse covariance of the entry's mean
  Eigen::VectorXi entry_count_;
  int count_ = 0, next_ = 0, last_ = -1;
  int accepted_ = 0, rejected_ = 0;
  bool clamped_ = false;
  double std_ratio_ = 1.0;
  double tcp_std_ = std::numeric_limits<double>::infinity();
  // Scratch.
  Eigen::VectorXd q_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
};

}  // namespace ambidex::execution
