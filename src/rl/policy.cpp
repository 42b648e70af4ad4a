#include "rl/policy.h"

#include <cmath>
#include <numbers>

#include "core/error.h"

namespace exo::rl {

namespace {

MlpOptions net_options(int in, const std::vector<int>& hidden, int out, Activation act, double out_gain) {
  MlpOptions o;
  o.sizes.push_back(in);
  o.sizes.insert(o.sizes.end(), hidden.begin(), hidden.end());
  o.sizes.push_back(out);
  o.activation = act;
  o.output_gain = out_gain;
  return o;
}

}  // namespace

std::optional<std::string> PolicyOptions::validate() const {
  if (observation_size < 1) return "policy: expected observation_size ≥ 1, got " + std::to_string(observation_size);
  if (action_size < 1) return "policy: expected action_size ≥ 1, got " + std::to_string(action_size);
  for (int h : actor_hidden)
    if (h < 1) return "policy: expected actor_hidden widths ≥ 1, got " + std::to_string(h);
  for (int h : critic_hidden)
    if (h < 1) return "policy: expected critic_hidden widths ≥ 1, got " + std::to_string(h);
  if (!(initial_std > 0)) return "policy: expected initial_std > 0, got " + std::to_string(initial_std);
  return std::nullopt;
}

template <typename T>
Eigen::Matrix<T, 1, Eigen::Dynamic> gaussian_log_prob(const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& A,
                                                      const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& M,
                                                      const Eigen::Matrix<T, Eigen::Dynamic, 1>& log_std) {
  const auto inv_std = (-log_std.array()).exp();
  const auto z = ((A - M).array().colwise() * inv_std);
  const T c = -log_std.sum() - T(0.5) * static_cast<T>(log_std.size()) * std::log(T(2) * std::numbers::pi_v<T>);
  return (T(-0.5) * z.square().colwise().sum() + c).matrix();
}

template <typename T>
T gaussian_entropy(const Eigen::Matrix<T, Eigen::Dynamic, 1>& log_std) {
  return log_std.sum() + T(0.5) * static_cast<T>(log_std.size()) *
                             std::log(T(2) * std::numbers::pi_v<T> * std::numbers::e_v<T>);
}

template <typename T>
ActorCritic<T>::ActorCritic(const PolicyOptions& options)
    : options_(options),
      actor_(net_options(options.observation_size, options.actor_hidden, std::max(1, options.action_size),
                         options.activation, 0.01)),
      critic_(net_options(options.observation_size, options.critic_hidden, 1, options.activation, 1.0)) {
  const auto err = options.validate();
  EXO_DEMAND(!err, err.value_or(""));
}

template <typename T>
void ActorCritic<T>::init(T* params, Rng& rng) const {
  actor_.init_orthogonal(params, rng);
  Eigen::Map<Vector>(params + log_std_offset(), options_.action_size)
      .setConstant(static_cast<T>(std::log(options_.initial_std)));
  critic_.init_orthogonal(params + critic_offset(), rng);
}

template class ActorCritic<float>;
template class ActorCritic<double>;
template Eigen::Matrix<float, 1, Eigen::Dynamic> gaussian_log_prob<float>(const Eigen::MatrixXf&,
                                                                          const Eigen::MatrixXf&,
                                                                          const Eigen::VectorXf&);
template Eigen::Matrix<double, 1, Eigen::Dynamic> gaussian_log_prob<double>(const Eigen::MatrixXd&,
                                                                            const Eigen::MatrixXd&,
                                                                            const Eigen::VectorXd&);
template float gaussian_entropy<float>(const Eigen::VectorXf&);
template double gaussian_entropy<double>(const Eigen::VectorXd&);

}  // namespace exo::rl
