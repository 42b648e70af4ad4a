#include "rl/normalizer.h"

#include "core/error.h"

namespace exo::rl {

namespace {

void combine(Eigen::VectorXd& mean, Eigen::VectorXd& var, double& count, const Eigen::VectorXd& b_mean,
             const Eigen::VectorXd& b_var, double b_count) {
  const double total = count + b_count;
  const Eigen::VectorXd delta = b_mean - mean;
  /* M2 = M2_a + M2_b + δ² n_a n_b / n (Chan, Golub & LeVeque 1979) */
  const Eigen::VectorXd m2 = var * count + b_var * b_count + delta.cwiseProduct(delta) * (count * b_count / total);
  mean += delta * (b_count / total);
  var = m2 / total;
  count = total;
}

}  // namespace

void RunningNormalizer::update(const Eigen::Ref<const Eigen::MatrixXd>& batch) {
  EXO_DEMAND(batch.rows() == size(), "normalizer: batch rows differ from its dimension");
  if (batch.cols() == 0) return;
  const double n = static_cast<double>(batch.cols());
  const Eigen::VectorXd b_mean = batch.rowwise().mean();
  const Eigen::VectorXd b_var = (batch.colwise() - b_mean).rowwise().squaredNorm() / n;
  combine(mean, var, count, b_mean, b_var, n);
}

void RunningNormalizer::merge(const RunningNormalizer& other) {
  EXO_DEMAND(other.size() == size(), "normalizer merge: dimensions differ");
  combine(mean, var, count, other.mean, other.var, other.count);
}

}  // namespace exo::rl
