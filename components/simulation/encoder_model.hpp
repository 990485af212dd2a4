#pragma once
/// @file
/// What the joint encoders report: the true position plus a fixed per-joint calibration offset,
/// white noise, and quantisation. This is the belief-vs-truth gap the visual correction closes.
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace ambidex::simulation {

/// Parameters of EncoderModel (see SimulatorParams for the defaults).
struct EncoderModelParams {
  double offset_std = 0.0;  ///< std of the per-joint offset drawn once [rad]
  double noise_std = 0.0;   ///< std of the white noise per sample [rad]
  double quantum = 0.0;     ///< quantisation step [rad]; <= 0: none
  std::uint64_t seed = 1;
};

/// Turns true joint positions into encoder readings. Deterministic for a seed.
class EncoderModel final {
 public:
  /// Draws the offsets of `num_joints` joints from the seed.
  EncoderModel(std::size_t num_joints, const EncoderModelParams& params);

  /// Writes the reading of `truth` into `reading` (same size; no allocation). Real-time safe.
  /// @pre truth.size() == reading.size() == num_joints
  void Read(const Eigen::VectorXd& truth, Eigen::VectorXd& reading);

  /// Replaces the drawn calibration offset of one joint [rad].
  /// @pre joint < num_joints
  void SetOffset(std::size_t joint, double offset) {
    offsets_[static_cast<Eigen::Index>(joint)] = offset;
  }

  const Eigen::VectorXd& offsets() const { return offsets_; }

 private:
  EncoderModelParams params_;
  Eigen::VectorXd offsets_;
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace ambidex::simulation
