// Running observation statistics (Welford / Chan et al. parallel update) and the clipped standardisation that feeds
// the networks. Statistics are kept in double and are part of every checkpoint.
#pragma once

#include <Eigen/Dense>

namespace exo::rl {

/// Running mean and (population) variance of vectors, with merge, and the standardisation clip((x−μ)/√(σ²+ε), ±c).
struct RunningNormalizer {
  Eigen::VectorXd mean;   ///< running mean per dimension.
  Eigen::VectorXd var;    ///< running population variance per dimension (1 before any data).
  double count = 1e-4;    ///< number of samples seen (starts at 1e-4 as SB3's RunningMeanStd).
  double clip = 10.0;     ///< standardised values are clipped to ±clip (SB3 VecNormalize clip_obs).
  double epsilon = 1e-8;  ///< variance offset in the denominator.

  RunningNormalizer() = default;
  /// Zero mean, unit variance statistics of dimension n.
  explicit RunningNormalizer(int n) : mean(Eigen::VectorXd::Zero(n)), var(Eigen::VectorXd::Ones(n)) {}

  /// Dimension.
  int size() const { return static_cast<int>(mean.size()); }

  /// Adds the columns of a batch (n×B) to the statistics (Chan et al. 1979 parallel combination).
  void update(const Eigen::Ref<const Eigen::MatrixXd>& batch);

  /// Combines another normaliser's statistics into this one, as if its samples had been added here.
  void merge(const RunningNormalizer& other);

  /// Standardised, clipped copy of the columns of X (n×B), in the scalar type of out.
  template <typename T>
  void normalize(const Eigen::Ref<const Eigen::MatrixXd>& X,
                 Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& out) const {
    const Eigen::ArrayXd inv = (var.array() + epsilon).rsqrt();
    out = ((X.array().colwise() - mean.array()).colwise() * inv).cwiseMax(-clip).cwiseMin(clip).matrix()
              .template cast<T>();
  }
};

}  // namespace exo::rl
