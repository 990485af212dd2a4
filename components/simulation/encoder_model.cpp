#include "components/simulation/encoder_model.hpp"

#include <cmath>

#include "components/simulation/random_streams.hpp"

namespace ambidex::simulation {

EncoderModel::EncoderModel(std::size_t num_joints, const EncoderModelParams& params)
    : params_(params),
      offsets_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(num_joints))),
      noise_rng_(MakeStream(params.seed, RandomStream::kEncoderNoise)) {
  std::mt19937_64 offset_rng = MakeStream(params.seed, RandomStream::kEncoderOffset);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index i = 0; i < offsets_.size(); ++i)
    offsets_[i] = params_.offset_std * normal(offset_rng);
}

void EncoderModel::Read(const Eigen::VectorXd& truth, Eigen::VectorXd& reading) {
  for (Eigen::Index i = 0; i < truth.size(); ++i) {
    double value = truth[i] + offsets_[i];
    if (params_.noise_std > 0.0) value += params_.noise_std * normal_(noise_rng_);
    if (params_.quantum > 0.0) value = params_.quantum * std::round(value / params_.quantum);
    reading[i] = value;
  }
}

}  // namespace ambidex::simulation
