#include "rl/ppo.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace exo::rl {

std::optional<std::string> PpoOptions::validate() const {
  auto num = [](double v) { return std::to_string(v); };
  if (!(learning_rate > 0)) return "ppo: expected learning_rate > 0, got " + num(learning_rate);
  if (n_steps < 1) return "ppo: expected n_steps ≥ 1, got " + std::to_string(n_steps);
  if (n_epochs < 1) return "ppo: expected n_epochs ≥ 1, got " + std::to_string(n_epochs);
  if (minibatch_size < 2) return "ppo: expected minibatch_size ≥ 2, got " + std::to_string(minibatch_size);
  if (!(gamma >= 0 && gamma <= 1)) return "ppo: expected 0 ≤ gamma ≤ 1, got " + num(gamma);
  if (!(gae_lambda >= 0 && gae_lambda <= 1)) return "ppo: expected 0 ≤ gae_lambda ≤ 1, got " + num(gae_lambda);
  if (!(clip_range > 0)) return "ppo: expected clip_range > 0, got " + num(clip_range);
  if (std::isnan(clip_range_vf) || std::isnan(target_kl)) return "ppo: clip_range_vf/target_kl is NaN";
  if (!(ent_coef >= 0)) return "ppo: expected ent_coef ≥ 0, got " + num(ent_coef);
  if (!(vf_coef >= 0)) return "ppo: expected vf_coef ≥ 0, got " + num(vf_coef);
  if (auto e = adam.validate()) return "ppo: " + *e;
  return std::nullopt;
}

void RolloutBuffer::resize(int t, int n, int obs_size, int act_size) {
  n_steps = t;
  n_envs = n;
  observation_size = obs_size;
  action_size = act_size;
  const int m = t * n;
  obs.resize(obs_size, m);
  actions.resize(act_size, m);
  log_probs.resize(m);
  values.resize(m);
  rewards.setZero(m);
  terminated.assign(m, 0);
  truncated.assign(m, 0);
  bootstrap_values.setZero(m);
  last_values.setZero(n);
  advantages.setZero(m);
  returns.setZero(m);
}

void compute_gae(double gamma, double lambda, RolloutBuffer& buf) {
  const int T = buf.n_steps, N = buf.n_envs;
  EXO_DEMAND(buf.values.size() == T * N && buf.rewards.size() == T * N, "gae: buffer not filled");
  for (int e = 0; e < N; ++e) {
    double next_adv = 0.0;
    for (int t = T - 1; t >= 0; --t) {
      const int i = t * N + e;
      const bool done = buf.terminated[i] || buf.truncated[i];
      double next_value;
      if (buf.terminated[i])
        next_value = 0.0;
      else if (buf.truncated[i])
        next_value = buf.bootstrap_values[i];
      else
        next_value = (t + 1 < T) ? buf.values[i + N] : buf.last_values[e];
      const double delta = buf.rewards[i] + gamma * next_value - buf.values[i];
      next_adv = delta + (done ? 0.0 : gamma * lambda * next_adv);
      buf.advantages[i] = next_adv;
    }
  }
  buf.returns = buf.advantages + buf.values;
}

void scale_rewards(double gamma, double clip, RolloutBuffer& buf, Eigen::VectorXd& returns,
                   RunningNormalizer& return_stats) {
  const int T = buf.n_steps, N = buf.n_envs;
  EXO_DEMAND(returns.size() == N && return_stats.size() == 1, "scale_rewards: wrong sizes");
  for (int t = 0; t < T; ++t) {
    for (int e = 0; e < N; ++e) returns[e] = returns[e] * gamma + buf.rewards[t * N + e];
    return_stats.update(returns.transpose());
    const double inv = 1.0 / std::sqrt(return_stats.var[0] + 1e-8);
    for (int e = 0; e < N; ++e) {
      const int i = t * N + e;
      buf.rewards[i] = std::clamp(buf.rewards[i] * inv, -clip, clip);
      if (buf.terminated[i] || buf.truncated[i]) returns[e] = 0.0;
    }
  }
}

double explained_variance(const Eigen::VectorXd& predicted, const Eigen::VectorXd& target) {
  auto var = [](const Eigen::VectorXd& x) { return (x.array() - x.mean()).square().mean(); };
  const double vy = var(target);
  if (vy == 0) return std::nan("");
  return 1.0 - var(target - predicted) / vy;
}

template <typename T>
PpoLossTerms compute_ppo_loss(const ActorCritic<T>& policy, const T* params, const PpoMinibatch<T>& mb,
                              const PpoOptions& o, double inv_batch, PpoLossWorkspace<T>& ws, T* grad) {
  using Matrix = typename ActorCritic<T>::Matrix;
  using Vector = typename ActorCritic<T>::Vector;
  const int B = static_cast<int>(mb.obs.cols());
  const int a = policy.options().action_size;
  const Matrix& mean = policy.mean_action(params, mb.obs, ws.net);
  const Matrix& value = policy.value(params, mb.obs, ws.net);
  const Vector log_std = policy.log_std(params);
  const Eigen::Array<T, Eigen::Dynamic, 1> inv_std = (-log_std.array()).exp();
  const Eigen::Array<T, Eigen::Dynamic, Eigen::Dynamic> z = (mb.actions - mean).array().colwise() * inv_std;
  const Eigen::Matrix<T, 1, Eigen::Dynamic> logp = gaussian_log_prob<T>(mb.actions, mean, log_std);
  const T ent = gaussian_entropy<T>(log_std);
  const double eps = o.clip_range, inv = inv_batch;

  PpoLossTerms out;
  Eigen::Matrix<T, 1, Eigen::Dynamic> coef(B);  // ∂(policy loss)/∂ log π per sample
  Eigen::Matrix<T, 1, Eigen::Dynamic> dv(B);    // ∂(value loss)/∂V per sample
  for (int b = 0; b < B; ++b) {
    const double log_ratio = static_cast<double>(logp[b]) - static_cast<double>(mb.old_log_probs[b]);
    const double ratio = std::exp(log_ratio);
    const double A = mb.advantages[b];
    const double s1 = A * ratio, s2 = A * std::clamp(ratio, 1.0 - eps, 1.0 + eps);
    out.policy_loss -= std::min(s1, s2) * inv;
    coef[b] = static_cast<T>(s1 <= s2 ? -A * ratio * inv : 0.0);
    out.approx_kl += ((ratio - 1.0) - log_ratio) * inv;
    out.clip_fraction += (std::abs(ratio - 1.0) > eps ? 1.0 : 0.0) * inv;
    const double V = value(0, b), R = mb.returns[b], Vold = mb.old_values[b];
    const double e1 = V - R;
    if (o.clip_range_vf > 0) {
      const double dvc = V - Vold;
      const double vc = Vold + std::clamp(dvc, -o.clip_range_vf, o.clip_range_vf);
      const double e2 = vc - R;
      if (e1 * e1 >= e2 * e2) {
        out.value_loss += 0.5 * e1 * e1 * inv;
        dv[b] = static_cast<T>(e1 * inv);
      } else {
        out.value_loss += 0.5 * e2 * e2 * inv;
        dv[b] = static_cast<T>(std::abs(dvc) <= o.clip_range_vf ? e2 * inv : 0.0);
      }
    } else {
      out.value_loss += 0.5 * e1 * e1 * inv;
      dv[b] = static_cast<T>(e1 * inv);
    }
  }
  out.entropy = static_cast<double>(ent) * B * inv;
  out.loss = out.policy_loss + o.vf_coef * out.value_loss - o.ent_coef * out.entropy;
  if (!grad) return out;

  /* ∂ log π/∂μ = z/σ, ∂ log π/∂ log σ = z² − 1 */
  ws.d_mean = ((z.colwise() * inv_std).rowwise() * coef.array()).matrix();
  policy.actor().backward(params, ws.net.actor, ws.d_mean, grad);
  Eigen::Map<Vector> g_log_std(grad + policy.log_std_offset(), a);
  g_log_std += ((z.square() - T(1)).rowwise() * coef.array()).rowwise().sum().matrix();
  g_log_std.array() -= static_cast<T>(o.ent_coef * B * inv);
  ws.d_value = static_cast<T>(o.vf_coef) * dv;
  policy.critic().backward(params + policy.critic_offset(), ws.net.critic, ws.d_value,
                           grad + policy.critic_offset());
  return out;
}

template PpoLossTerms compute_ppo_loss<float>(const ActorCritic<float>&, const float*, const PpoMinibatch<float>&,
                                              const PpoOptions&, double, PpoLossWorkspace<float>&, float*);
template PpoLossTerms compute_ppo_loss<double>(const ActorCritic<double>&, const double*,
                                               const PpoMinibatch<double>&, const PpoOptions&, double,
                                               PpoLossWorkspace<double>&, double*);

PpoStats update_ppo(const ActorCritic<float>& policy, Eigen::VectorXf& params, AdamState<float>& adam,
                    const RolloutBuffer& buf, const PpoOptions& o, double lr, Rng& rng, WorkerPool& pool,
                    PpoUpdateWorkspace& ws) {
  const int n = buf.size();
  const int mbs = std::min(o.minibatch_size, n);
  const int n_mb = n / mbs;  // a ragged tail (n mod mbs samples) is left out of each epoch, as CleanRL does
  const int workers = pool.size();
  /* fixed chunks of samples and of parameters, whatever the number of workers */
  const int n_chunks = (mbs + kPpoGradientChunk - 1) / kPpoGradientChunk;
  const int np = static_cast<int>(params.size());
  const int n_blocks = (np + kPpoNormBlock - 1) / kPpoNormBlock;
  ws.chunks.resize(n_chunks);
  ws.loss.resize(n_chunks);
  ws.grads.resize(n_chunks);
  ws.terms.resize(n_chunks);
  PpoStats stats;
  stats.learning_rate = lr;
  stats.explained_variance = explained_variance(buf.values, buf.returns);

  std::vector<int> perm(n);
  Eigen::VectorXf adv_mb(mbs);
  Eigen::VectorXf total_grad(np);
  std::vector<double> block_sq(n_blocks), block_sq_actor(n_blocks, 0.0), block_sq_critic(n_blocks, 0.0);
  for (int epoch = 0; epoch < o.n_epochs && !stats.stopped_early; ++epoch) {
    ++stats.epochs;
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(static_cast<std::uint64_t>(i) + 1)]);
    for (int m = 0; m < n_mb; ++m) {
      const int* idx = perm.data() + m * mbs;
      /* advantage standardisation over the whole minibatch (unbiased std, as torch.std) */
      for (int b = 0; b < mbs; ++b) adv_mb[b] = static_cast<float>(buf.advantages[idx[b]]);
      if (o.normalize_advantage) {
        const double mean = adv_mb.cast<double>().mean();
        const double sd = std::sqrt((adv_mb.cast<double>().array() - mean).square().sum() / (mbs - 1));
        adv_mb = ((adv_mb.cast<double>().array() - mean) / (sd + 1e-8)).cast<float>().matrix();
      }
      const double inv = 1.0 / mbs;
      pool.run(n_chunks, [&](int k) {
        const int lo = k * kPpoGradientChunk;
        const int cb = std::min(mbs, lo + kPpoGradientChunk) - lo;
        PpoMinibatch<float>& c = ws.chunks[k];
        c.obs.resize(buf.observation_size, cb);
        c.actions.resize(buf.action_size, cb);
        c.old_log_probs.resize(cb);
        c.old_values.resize(cb);
        c.advantages.resize(cb);
        c.returns.resize(cb);
        for (int b = 0; b < cb; ++b) {
          const int i = idx[lo + b];
          c.obs.col(b) = buf.obs.col(i);
          c.actions.col(b) = buf.actions.col(i);
          c.old_log_probs[b] = static_cast<float>(buf.log_probs[i]);
          c.old_values[b] = static_cast<float>(buf.values[i]);
          c.advantages[b] = adv_mb[lo + b];
          c.returns[b] = static_cast<float>(buf.returns[i]);
        }
        ws.grads[k].setZero(np);
        ws.terms[k] = compute_ppo_loss<float>(policy, params.data(), c, o, inv, ws.loss[k], ws.grads[k].data());
      });
      PpoLossTerms t;
      for (int k = 0; k < n_chunks; ++k) {
        t.loss += ws.terms[k].loss;
        t.policy_loss += ws.terms[k].policy_loss;
        t.value_loss += ws.terms[k].value_loss;
        t.entropy += ws.terms[k].entropy;
        t.approx_kl += ws.terms[k].approx_kl;
        t.clip_fraction += ws.terms[k].clip_fraction;
      }
      /* SB3: stop before the step once the policy has moved too far */
      if (o.target_kl > 0 && t.approx_kl > 1.5 * o.target_kl) {
        stats.stopped_early = true;
        break;
      }
      /* the actor's parameters (with log σ) are [0, co), the critic's [co, np) */
      const int co = policy.critic_offset();
      /* gradient reduction in chunk order and squared norms per parameter block, blocks spread over the workers */
      pool.run(n_blocks, [&](int blk) {
        const int lo = blk * kPpoNormBlock, hi = std::min(np, lo + kPpoNormBlock);
        auto seg = total_grad.segment(lo, hi - lo);
        seg = ws.grads[0].segment(lo, hi - lo);
        for (int k = 1; k < n_chunks; ++k) seg += ws.grads[k].segment(lo, hi - lo);
        block_sq[blk] = static_cast<double>(seg.squaredNorm());
        if (o.clip_per_network) {
          const int mid = std::clamp(co, lo, hi);
          block_sq_actor[blk] = static_cast<double>(total_grad.segment(lo, mid - lo).squaredNorm());
          block_sq_critic[blk] = static_cast<double>(total_grad.segment(mid, hi - mid).squaredNorm());
        }
      });
      double sq = 0, sq_actor = 0, sq_critic = 0;
      for (int blk = 0; blk < n_blocks; ++blk) {
        sq += block_sq[blk];
        sq_actor += block_sq_actor[blk];
        sq_critic += block_sq_critic[blk];
      }
      const double norm = std::sqrt(sq);  // logged as train/grad_norm either way
      const double norm_actor = o.clip_per_network ? std::sqrt(sq_actor) : norm;
      const double norm_critic = o.clip_per_network ? std::sqrt(sq_critic) : norm;
      if (adam.m.size() != np) adam.reset(np);
      ++adam.t;
      /* the Adam step is elementwise: any split over the workers gives the same bytes */
      pool.run(workers, [&](int w) {
        const int lo = static_cast<int>(static_cast<long>(np) * w / workers);
        const int hi = static_cast<int>(static_cast<long>(np) * (w + 1) / workers);
        const int mid = std::clamp(co, lo, hi);
        update_adam_range<float>(o.adam, lr, norm_actor, adam, params.data(), total_grad.data(), lo, mid);
        update_adam_range<float>(o.adam, lr, norm_critic, adam, params.data(), total_grad.data(), mid, hi);
      });
      stats.grad_norm += norm;
      ++stats.gradient_steps;
      stats.loss += t.loss;
      stats.policy_loss += t.policy_loss;
      stats.value_loss += t.value_loss;
      stats.entropy += t.entropy;
      stats.approx_kl += t.approx_kl;
      stats.clip_fraction += t.clip_fraction;
    }
  }
  if (stats.gradient_steps > 0) {
    const double k = 1.0 / stats.gradient_steps;
    stats.loss *= k;
    stats.policy_loss *= k;
    stats.value_loss *= k;
    stats.entropy *= k;
    stats.approx_kl *= k;
    stats.clip_fraction *= k;
    stats.grad_norm *= k;
  }
  stats.std_mean = policy.log_std(params.data()).array().exp().cast<double>().mean();
  return stats;
}

}  // namespace exo::rl
